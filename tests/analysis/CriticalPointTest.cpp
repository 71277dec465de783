// nu_c and the exponents from synthetic flow curves whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "analysis/CriticalPoint.hpp"
#include "tests/analysis/SyntheticTable.hpp"

using namespace jamsweep;
using namespace jamsweep::analysis;
using jamsweep::test::SyntheticModel;
using jamsweep::test::syntheticTable;

TEST(CriticalPoint, ExactPowerLawsGiveNuCAndTheExponentsExactly) {
    const SyntheticModel m;
    const CriticalPoint cp = findCriticalPoint(syntheticTable(m, nullptr));
    ASSERT_TRUE(cp.found) << cp.problem;
    EXPECT_DOUBLE_EQ(cp.gamma_lo, 1e-5);
    EXPECT_NEAR(cp.gamma_hi, 1e-3, 1e-15);
    EXPECT_NEAR(cp.from_sigma.nu, m.nu_c, 1e-9);
    EXPECT_NEAR(cp.from_pi.nu, m.nu_c, 1e-9);
    EXPECT_NEAR(cp.alpha.value, m.alpha, 1e-9);
    EXPECT_NEAR(cp.beta.value, m.beta, 1e-9);
    EXPECT_NEAR(cp.phi, 0.2, 1e-9); // 2 (5/7 - 4/7) / (2 - 4/7) = 1/5
    // The window slope varies with nu here (the bending is centred off the window).
    EXPECT_GT(std::abs(cp.alpha.dvalue_dnu), 1.0);
}

TEST(CriticalPoint, NoisyDataRecoverTheAnswersWithinTheirErrorsAndTheErrorsAreHonest) {
    const SyntheticModel m;
    const int trials = 200;
    double pull_nu = 0, pull_nu_c = 0, pull_alpha = 0, pull_beta = 0;
    int within_3 = 0;
    for (int t = 0; t < trials; ++t) {
        std::mt19937_64 rng(1000 + t);
        const CriticalPoint cp = findCriticalPoint(syntheticTable(m, &rng));
        ASSERT_TRUE(cp.found) << cp.problem;
        pull_nu += std::pow((cp.from_sigma.nu - m.nu_c) / cp.from_sigma.nu_err, 2);
        pull_nu_c += std::pow((cp.nu_c - m.nu_c) / cp.nu_c_err, 2);
        pull_alpha += std::pow((cp.alpha.value - m.alpha) / cp.alpha.error, 2);
        pull_beta += std::pow((cp.beta.value - m.beta) / cp.beta.error, 2);
        within_3 +=
            std::abs(cp.nu_c - m.nu_c) < 3 * cp.nu_c_err && std::abs(cp.phi - 0.2) < 3 * cp.phi_err;
        EXPECT_LT(cp.nu_c_err, 0.005); // and not so wide as to be useless
    }
    // Root-mean-square pulls near 1: the quoted errors are neither optimistic nor inflated
    // (with 200 trials the RMS is known to about +-5%).
    std::printf("RMS pulls over %d trials: nu_c(Sigma) %.3f, nu_c %.3f, alpha %.3f, beta %.3f\n",
                trials, std::sqrt(pull_nu / trials), std::sqrt(pull_nu_c / trials),
                std::sqrt(pull_alpha / trials), std::sqrt(pull_beta / trials));
    for (double p : {pull_nu, pull_nu_c, pull_alpha, pull_beta}) {
        EXPECT_GT(std::sqrt(p / trials), 0.7);
        EXPECT_LT(std::sqrt(p / trials), 1.3);
    }
    EXPECT_GE(within_3, trials * 97 / 100);
}

TEST(CriticalPoint, ANuCOutsideTheGridIsReportedNotInvented) {
    SyntheticModel m;
    m.nu_c = 0.70; // every measured nu is below it: curvatures all negative
    const CriticalPoint cp = findCriticalPoint(syntheticTable(m, nullptr));
    EXPECT_FALSE(cp.found);
    EXPECT_NE(cp.problem.find("above the grid"), std::string::npos) << cp.problem;
    m.nu_c = 0.60;
    const CriticalPoint below = findCriticalPoint(syntheticTable(m, nullptr));
    EXPECT_FALSE(below.found);
    EXPECT_NE(below.problem.find("below the grid"), std::string::npos) << below.problem;
}

TEST(CriticalPoint, TheWindowCanBeChosen) {
    const SyntheticModel m;
    CriticalPointOptions o;
    o.gamma_max = 1e-2;
    const CriticalPoint cp = findCriticalPoint(syntheticTable(m, nullptr), o);
    ASSERT_TRUE(cp.found);
    EXPECT_EQ(cp.sigma_shapes.front().points, 7);
    EXPECT_NEAR(cp.nu_c, m.nu_c, 1e-9);
    o.gamma_max = 1e-6;
    EXPECT_FALSE(findCriticalPoint(syntheticTable(m, nullptr), o).found);
}

TEST(CriticalPoint, TheWindowCanStartAboveTheSmallestGamma) {
    // From 5e-4 (not a grid value): the window starts at the next measured Gamma, 10^-3, and by
    // default spans two decades, 10^-3 .. 10^-1, five points per nu; the exact power laws at nu_c
    // still give nu_c and the exponents exactly.
    const SyntheticModel m;
    CriticalPointOptions o;
    o.gamma_min = 5e-4;
    CriticalPoint cp = findCriticalPoint(syntheticTable(m, nullptr), o);
    ASSERT_TRUE(cp.found) << cp.problem;
    EXPECT_NEAR(cp.gamma_lo, 1e-3, 1e-15);
    EXPECT_NEAR(cp.gamma_hi, 1e-1, 1e-13);
    EXPECT_EQ(cp.sigma_shapes.front().points, 5);
    EXPECT_NEAR(cp.nu_c, m.nu_c, 1e-9);
    EXPECT_NEAR(cp.alpha.value, m.alpha, 1e-9);
    // With gamma_max as well: 10^-3 .. 10^-2, three points.
    o.gamma_max = 1e-2;
    cp = findCriticalPoint(syntheticTable(m, nullptr), o);
    ASSERT_TRUE(cp.found) << cp.problem;
    EXPECT_EQ(cp.sigma_shapes.front().points, 3);
    // Above every measured Gamma: refused with the reason.
    o = {};
    o.gamma_min = 1.0;
    cp = findCriticalPoint(syntheticTable(m, nullptr), o);
    EXPECT_FALSE(cp.found);
    EXPECT_NE(cp.problem.find("gamma-min 1"), std::string::npos) << cp.problem;
}

TEST(CriticalPoint, PhiRelationPropagatesErrors) {
    const PhiRelation r = phiFromExponents(5.0 / 7, 0.01, 4.0 / 7, 0.0, 0.0);
    EXPECT_NEAR(r.phi, 0.2, 1e-12);
    // d phi / d alpha = 2 / (2 - beta) = 1.4
    EXPECT_NEAR(r.error, 0.014, 1e-12);
    const PhiRelation b = phiFromExponents(5.0 / 7, 0.0, 4.0 / 7, 0.01, 0.0);
    // d phi / d beta = 2 (alpha - 2) / (2 - beta)^2 = -1.26
    EXPECT_NEAR(b.error, 0.0126, 1e-12);
    // Fully correlated errors (cov = sigma_a sigma_b): |g_a sigma_a + g_b sigma_b|, against a
    // finite difference of phi along the common direction.
    const PhiRelation c = phiFromExponents(5.0 / 7, 0.01, 4.0 / 7, 0.01, 1e-4);
    EXPECT_NEAR(c.error, std::abs(1.4 * 0.01 - 1.26 * 0.01), 1e-12);
    const double h = 1e-6;
    const double fd = (phiFromExponents(5.0 / 7 + h, 0, 4.0 / 7 + h, 0, 0).phi -
                       phiFromExponents(5.0 / 7 - h, 0, 4.0 / 7 - h, 0, 0).phi) /
                      (2 * h);
    EXPECT_NEAR(c.error, std::abs(fd) * 0.01, 1e-9);
}

TEST(CriticalPoint, VolumeFractionsLeftOutForGapsInTheWindowAreNamed) {
    // The grid above nu_c lacks its slowest rate (a campaign still running): the default window
    // keeps only nu <= 0.64, all below nu_c, and the message says which fractions sat out and
    // which Gamma they lack, instead of only "nu_c lies above the grid".
    const SyntheticModel m;
    ModelTable t = syntheticTable(m, nullptr);
    std::erase_if(t.points, [](const StatePoint& p) { return p.nu > 0.6425 && p.gamma < 2e-5; });
    const CriticalPoint cp = findCriticalPoint(t);
    EXPECT_FALSE(cp.found);
    const std::vector<double> left_out{0.645, 0.65, 0.655, 0.66, 0.665, 0.67};
    ASSERT_EQ(cp.sigma_gaps.nus.size(), left_out.size());
    for (std::size_t i = 0; i < left_out.size(); ++i)
        EXPECT_NEAR(cp.sigma_gaps.nus[i], left_out[i], 1e-12);
    for (const std::vector<double>& missing : cp.sigma_gaps.missing) {
        ASSERT_EQ(missing.size(), 1u);
        EXPECT_NEAR(missing[0], 1e-5, 1e-15);
    }
    EXPECT_EQ(cp.pi_gaps.nus, cp.sigma_gaps.nus);
    EXPECT_NE(cp.problem.find("above the grid; left out, lacking a usable point in the window: "
                              "nu = 0.645, 0.65, 0.655, 0.66, 0.665, 0.67 (Gamma = 1e-05)"),
              std::string::npos)
        << cp.problem;
    // One more fraction without its two slowest rates is named apart, with both.
    ModelTable fewer = t;
    std::erase_if(fewer.points, [](const StatePoint& p) {
        return std::abs(p.nu - 0.62) < 1e-9 && p.gamma < 4e-5;
    });
    const CriticalPoint two = findCriticalPoint(fewer);
    EXPECT_NE(two.problem.find("window: nu = 0.62 (Gamma = 1e-05, 3.16228e-05); nu = 0.645, 0.65, "
                               "0.655, 0.66, 0.665, 0.67 (Gamma = 1e-05)"),
              std::string::npos)
        << two.problem;
    // A window that starts above the gap has none and finds nu_c.
    CriticalPointOptions o;
    o.gamma_min = 3e-5;
    const CriticalPoint above = findCriticalPoint(t, o);
    ASSERT_TRUE(above.found) << above.problem;
    EXPECT_TRUE(above.sigma_gaps.nus.empty());
    EXPECT_NEAR(above.nu_c, m.nu_c, 1e-9);
    // A complete grid has no gaps.
    EXPECT_TRUE(findCriticalPoint(syntheticTable(m, nullptr)).sigma_gaps.nus.empty());
}
