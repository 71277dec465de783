// The direct constant-pressure runs against the inversion: which pairs are compared, why the
// others are not, and the deviations in units of the combined error.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/DirectComparison.hpp"

namespace jamsweep::analysis {
namespace {

DirectPoint direct(double pi_target, double gamma) {
    DirectPoint d;
    d.pi_target = pi_target;
    d.gamma = gamma;
    d.nu = {0.64, 0.003};
    d.sigma = {2e-4, 4e-6}; // 2%
    d.pi = {1e-3, 1.5e-5};  // 1.5%
    d.sigma_pi_corr = 0.5;
    d.runs = 1;
    return d;
}

InversionPoint inverted(double pi_target, double gamma) {
    InversionPoint p;
    p.pi_target = pi_target;
    p.gamma = gamma;
    p.status = InversionStatus::Ok;
    p.nu = 0.636;
    p.nu_err = 0.004;
    p.friction = 0.19;
    p.friction_err = 0.006;
    return p;
}

TEST(DirectComparison, DeviationsAreInUnitsOfTheCombinedError) {
    // Pi* and Gamma as a campaign file and a computed grid value write them: the same point.
    const auto c = compareDirect({direct(1.25e-3, 1e-4)},
                                 {inverted(1.25e-3 * (1 + 1e-12), 1e-4 * (1 - 1e-12))});
    ASSERT_EQ(c.size(), 1u);
    ASSERT_TRUE(c[0].compared) << c[0].note;
    EXPECT_TRUE(c[0].note.empty());
    EXPECT_NEAR(c[0].nu_deviation, (0.64 - 0.636) / 0.005, 1e-12); // 3-4-5
    // sigma/p = 0.2 with (2%, 1.5%, rho 0.5): relative sqrt(4 + 2.25 - 3) = 1.803% of 0.2.
    const double f_err = 0.2 * std::sqrt(4e-4 + 2.25e-4 - 2 * 0.5 * 2e-2 * 1.5e-2);
    EXPECT_NEAR(c[0].friction.value, 0.2, 1e-15);
    EXPECT_NEAR(c[0].friction.error, f_err, 1e-15);
    EXPECT_NEAR(c[0].friction_deviation, (0.2 - 0.19) / std::hypot(f_err, 0.006), 1e-12);
    EXPECT_NEAR(c[0].inertial.value, 1e-4 / std::sqrt(1e-3), 1e-15);
    EXPECT_NEAR(c[0].inertial.error, c[0].inertial.value * 0.5 * 0.015, 1e-15);
}

TEST(DirectComparison, EachDirectRunIsListedWithWhyItIsNotCompared) {
    EXPECT_EQ(compareDirect({direct(1e-3, 1e-4)}, {}).front().note,
              "no constant-volume results to invert");
    EXPECT_EQ(compareDirect({direct(1e-3, 1e-4)}, {inverted(2e-3, 1e-4)}).front().note,
              "Pi* = 0.001 was not inverted");
    EXPECT_EQ(compareDirect({direct(1e-3, 1e-4)}, {inverted(1e-3, 1e-3)}).front().note,
              "no constant-volume results at this Gamma");
    InversionPoint below = inverted(1e-3, 1e-4);
    below.status = InversionStatus::BelowRange;
    below.note = "Pi from 2e-3 up";
    EXPECT_EQ(compareDirect({direct(1e-3, 1e-4)}, {below}).front().note,
              "inversion below_range: Pi from 2e-3 up");
    DirectPoint no_error = direct(1e-3, 1e-4);
    no_error.nu.error = std::nan("");
    const auto c = compareDirect({no_error}, {inverted(1e-3, 1e-4)});
    EXPECT_FALSE(c.front().compared);
    EXPECT_EQ(c.front().note, "the direct run has no error for nu");
    DirectPoint no_sigma_error = direct(1e-3, 1e-4);
    no_sigma_error.sigma.error = std::nan("");
    EXPECT_EQ(compareDirect({no_sigma_error}, {inverted(1e-3, 1e-4)}).front().note,
              "the direct run has no error for sigma/p");
    for (const bool nu : {true, false}) {
        InversionPoint p = inverted(1e-3, 1e-4);
        (nu ? p.nu_err : p.friction_err) = std::nan("");
        const auto one = compareDirect({direct(1e-3, 1e-4)}, {p});
        EXPECT_FALSE(one.front().compared);
        EXPECT_EQ(one.front().note, nu ? "the inversion has no error for nu"
                                       : "the inversion has no error for sigma/p");
    }
    // Every direct run gets a row, in order, compared or not; the pair found is the one at its own
    // Pi* and Gamma among several.
    const auto all =
        compareDirect({direct(1e-3, 1e-4), direct(1e-3, 1e-3), direct(5e-5, 1e-4)},
                      {inverted(1e-3, 1e-3), inverted(1e-3, 1e-4), inverted(2e-3, 1e-4)});
    ASSERT_EQ(all.size(), 3u);
    EXPECT_TRUE(all[0].compared);
    EXPECT_DOUBLE_EQ(all[0].inverted.gamma, 1e-4);
    EXPECT_TRUE(all[1].compared);
    EXPECT_DOUBLE_EQ(all[1].inverted.gamma, 1e-3);
    EXPECT_FALSE(all[2].compared);
    EXPECT_EQ(all[2].note, "Pi* = 5e-05 was not inverted");
}

} // namespace
} // namespace jamsweep::analysis
