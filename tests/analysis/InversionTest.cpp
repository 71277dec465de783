// The nu(Gamma, Pi) inversion on a known monotone Pi(nu, Gamma), and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "analysis/Inversion.hpp"

using namespace jamsweep::analysis;

namespace {

// ln Pi = ln 0.01 + 0.5 ln(Gamma / 1e-3) + 30 (nu - 0.64) + 200 (nu - 0.64)^2, increasing in nu on
// [0.60, 0.68]; Sigma = 0.3 Pi I^0.2 with I = Gamma / sqrt(Pi), so sigma/p = 0.3 I^(1/5) exactly.
double logPi(double nu, double gamma) {
    return std::log(0.01) + 0.5 * std::log(gamma / 1e-3) + 30 * (nu - 0.64) +
           200 * (nu - 0.64) * (nu - 0.64);
}
double trueNu(double pi, double gamma) {
    // Solve 200 d^2 + 30 d - c = 0 for d = nu - 0.64.
    const double c = std::log(pi) - std::log(0.01) - 0.5 * std::log(gamma / 1e-3);
    return 0.64 + (-30 + std::sqrt(900 + 800 * c)) / 400;
}

StatePoint point(double nu, double gamma) {
    StatePoint p;
    p.nu = nu;
    p.gamma = gamma;
    p.pi.value = std::exp(logPi(nu, gamma));
    p.pi.error = 0.01 * p.pi.value;
    p.sigma.value = 0.3 * p.pi.value * std::pow(gamma / std::sqrt(p.pi.value), 0.2);
    p.sigma.error = 0.01 * p.sigma.value;
    return p;
}

ModelTable table(double nu_step = 0.01) {
    ModelTable t;
    t.model = {"linear", 1728, 1.0, 0.05};
    for (double nu = 0.60; nu <= 0.68 + 1e-9; nu += nu_step)
        for (double gamma : {1e-4, 1e-3, 1e-2})
            t.points.push_back(point(nu, gamma));
    return t;
}

} // namespace

TEST(Inversion, RecoversNuAndTheFrictionOfAKnownModel) {
    // Inside the measured range at all three Gamma (1.3e-3 .. 1.44e-2 at Gamma = 1e-4, 4.2e-3 ..
    // 4.6e-2 at 1e-3, 1.31e-2 .. 0.144 at 1e-2).
    const double target = 0.014;
    const auto pts = invertAtPressure(table(), target);
    ASSERT_EQ(pts.size(), 3u);
    int ok = 0;
    for (const InversionPoint& p : pts) {
        if (p.status != InversionStatus::Ok) continue;
        ++ok;
        const double nu = trueNu(target, p.gamma);
        EXPECT_NEAR(p.nu, nu, std::max(p.nu_err, 1e-12)) << "Gamma " << p.gamma;
        EXPECT_LT(std::abs(p.nu - nu), 2e-4);
        // 1% on Pi over d ln Pi / d nu ~ 30: the error is about 3e-4 in nu.
        EXPECT_GT(p.nu_err, 2e-4);
        EXPECT_LT(p.nu_err, 1e-3);
        EXPECT_DOUBLE_EQ(p.inertial, p.gamma / std::sqrt(target));
        EXPECT_NEAR(p.friction, 0.3 * std::pow(p.inertial, 0.2), 3 * p.friction_err);
    }
    EXPECT_EQ(ok, 3);
}

TEST(Inversion, TargetsOutsideTheMeasuredRangeAreReportedNotExtrapolated) {
    // At Gamma = 1e-4 the grid spans Pi = 0.01 sqrt(0.1) e^(-1.2 + 0.32) .. e^(1.2 + 0.32).
    const auto low = invertAtPressure(table(), 1e-5);
    const auto high = invertAtPressure(table(), 1.0);
    for (const auto& p : low) {
        EXPECT_EQ(p.status, InversionStatus::BelowRange);
        EXPECT_NE(p.note.find("measured Pi"), std::string::npos);
        EXPECT_EQ(p.nu, 0.0);
    }
    for (const auto& p : high)
        EXPECT_EQ(p.status, InversionStatus::AboveRange);
    EXPECT_EQ(statusName(InversionStatus::BelowRange), "below_range");
}

TEST(Inversion, NonMonotoneDataAreFlagged) {
    ModelTable t = table();
    for (StatePoint& p : t.points)
        if (std::abs(p.nu - 0.65) < 1e-9 && p.gamma == 1e-3) p.pi.value *= 0.1;
    const auto pts = invertAtPressure(t, 0.01);
    int flagged = 0;
    for (const auto& p : pts)
        if (p.gamma == 1e-3) {
            EXPECT_EQ(p.status, InversionStatus::NotMonotone);
            EXPECT_NE(p.note.find("0.65"), std::string::npos) << p.note;
            ++flagged;
        }
    EXPECT_EQ(flagged, 1);
}

TEST(Inversion, PhiFittedOnTheInvertedCurve) {
    // Many Gamma values on a fine grid: sigma/p = 0.3 I^0.2 is recovered.
    ModelTable t;
    t.model = {"linear", 1728, 1.0, 0.05};
    for (double nu = 0.60; nu <= 0.68 + 1e-9; nu += 0.005)
        for (int k = 0; k <= 8; ++k) {
            t.points.push_back(point(nu, std::pow(10.0, -5 + 0.5 * k)));
        }
    const double target = 0.003;
    const auto pts = invertAtPressure(t, target);
    const FrictionFit f = fitFriction(pts, target, 1e-4, 1.0);
    ASSERT_TRUE(f.found) << f.problem;
    EXPECT_GE(f.points, 4);
    EXPECT_NEAR(f.phi, 0.2, 3 * f.phi_err);
    EXPECT_NEAR(f.phi, 0.2, 0.01);
    EXPECT_NEAR(f.prefactor, 0.3, 0.03);
    const FrictionFit none = fitFriction(pts, target, 10.0, 100.0);
    EXPECT_FALSE(none.found);
    EXPECT_NE(none.problem.find("needs 3"), std::string::npos);
}

// An I = Gamma / sqrt(Pi) at the window's end up to its last digits (Gamma = 10^-2.5 as a grid
// stores it, to 12 digits, and Pi = 10^-3 give 0.10000000000005) is in the window; one 0.1%
// beyond it is not.
TEST(Inversion, ThePhiWindowsEndsHoldAgainstRounding) {
    std::vector<InversionPoint> pts;
    for (double i : {1e-3 * (1 + 5e-13), 1e-2, 0.00316227766017 / std::sqrt(1e-3), 0.1 * 1.001}) {
        InversionPoint p;
        p.status = InversionStatus::Ok;
        p.pi_target = 1e-3;
        p.inertial = i;
        p.friction = 0.3 * std::pow(i, 0.2);
        p.friction_err = 0.01 * p.friction;
        pts.push_back(p);
    }
    ASSERT_GT(pts[2].inertial, 0.1) << "the rounding this test is about";
    const FrictionFit f = fitFriction(pts, 1e-3, 1e-3, 0.1);
    ASSERT_TRUE(f.found) << f.problem;
    EXPECT_EQ(f.points, 3);
    EXPECT_NEAR(f.phi, 0.2, 1e-9);
}

TEST(Inversion, AFallFarFromTheTargetDoesNotStopTheInversion) {
    // Noise makes Pi fall between nu = 0.67 and 0.68 at Gamma = 1e-3; a target near nu = 0.63 still
    // inverts, on the rising run of points around it, and gets the same nu as without the fall.
    ModelTable t = table();
    const double target = std::exp(logPi(0.633, 1e-3));
    const auto clean = invertAtPressure(t, target);
    for (StatePoint& p : t.points)
        if (std::abs(p.nu - 0.68) < 1e-9 && p.gamma == 1e-3)
            p.pi.value = std::exp(logPi(0.665, 1e-3));
    const auto noisy = invertAtPressure(t, target);
    for (std::size_t i = 0; i < noisy.size(); ++i)
        if (noisy[i].gamma == 1e-3) {
            ASSERT_EQ(noisy[i].status, InversionStatus::Ok) << noisy[i].note;
            EXPECT_NEAR(noisy[i].nu, 0.633, 2e-4);
            EXPECT_NEAR(noisy[i].nu, clean[i].nu, 2e-4);
        }
}

namespace {

// Every point with the correlation rho between the errors of Sigma and Pi (NaN: unknown).
ModelTable correlatedTable(double rho, double nu_step = 0.005) {
    ModelTable t = table(nu_step);
    for (StatePoint& p : t.points)
        p.sigma_pi_corr = rho;
    return t;
}

} // namespace

TEST(Inversion, TheSigmaPiCorrelationEntersTheFrictionErrorAsThePropagationSays) {
    // Here ln Sigma = const + 0.9 ln Pi at fixed Gamma, so S / P = 0.9 exactly, and with e_s = e_p
    // = 1%: err(rho)^2 = err(0)^2 - 2 (0.9) rho 1e-4 (relative errors); nu's error is Pi's alone.
    const double target = 0.014;
    const auto independent = invertAtPressure(correlatedTable(0.0), target);
    const auto unknown = invertAtPressure(correlatedTable(std::nan("")), target);
    const auto correlated = invertAtPressure(correlatedTable(0.9), target);
    ASSERT_EQ(correlated.size(), independent.size());
    int checked = 0;
    for (std::size_t i = 0; i < correlated.size(); ++i) {
        const InversionPoint &c = correlated[i], &z = independent[i];
        if (c.status != InversionStatus::Ok) continue;
        ++checked;
        EXPECT_NEAR(c.sigma_pi_corr, 0.9, 1e-12);
        EXPECT_TRUE(std::isnan(unknown[i].sigma_pi_corr));
        EXPECT_EQ(unknown[i].friction_err, z.friction_err) << "unknown counts as independent";
        EXPECT_EQ(c.nu_err, z.nu_err);
        EXPECT_EQ(c.friction, z.friction);
        const double rel0 = z.friction_err / z.friction, rel = c.friction_err / c.friction;
        EXPECT_NEAR(rel * rel, rel0 * rel0 - 2 * 0.9 * 0.9 * 1e-4, 2e-3 * rel0 * rel0);
        EXPECT_LT(rel, 0.6 * rel0);
        EXPECT_NEAR(c.sigma_err / c.sigma, rel, 1e-15);
    }
    EXPECT_EQ(checked, 3);
}

TEST(Inversion, WithCorrelatedNoiseTheErrorOfSigmaOverPMatchesItsScatter) {
    // 400 tables with Sigma and Pi each drawn with 1% Gaussian noise, correlated by 0.9 at every
    // point, as the runs' are: the scatter of the inverted ln(sigma/p) about the truth, in units of
    // the reported error, must be about 1 when the correlation is used, and far below 1 when the
    // errors are combined as independent (the bound the analysis falls back to).
    const double target = 0.014, rho = 0.9;
    std::mt19937_64 rng(42);
    std::normal_distribution<double> gauss(0.0, 1.0);
    double pull2 = 0, pull2_independent = 0;
    int n = 0;
    for (int rep = 0; rep < 400; ++rep) {
        ModelTable t = correlatedTable(rho, 0.01);
        for (StatePoint& p : t.points) {
            const double a = gauss(rng), b = rho * a + std::sqrt(1 - rho * rho) * gauss(rng);
            p.sigma.value *= 1 + 0.01 * a;
            p.pi.value *= 1 + 0.01 * b;
        }
        ModelTable u = t;
        for (StatePoint& p : u.points)
            p.sigma_pi_corr = std::nan("");
        const auto with = invertAtPressure(t, target), without = invertAtPressure(u, target);
        for (std::size_t i = 0; i < with.size(); ++i) {
            if (with[i].status != InversionStatus::Ok || with[i].gamma != 1e-3) continue;
            const double truth = 0.3 * std::pow(with[i].inertial, 0.2);
            const double d = std::log(with[i].friction / truth);
            pull2 += std::pow(d / (with[i].friction_err / with[i].friction), 2);
            pull2_independent += std::pow(d / (without[i].friction_err / without[i].friction), 2);
            ++n;
        }
    }
    ASSERT_GT(n, 300);
    const double rms = std::sqrt(pull2 / n), rms_independent = std::sqrt(pull2_independent / n);
    RecordProperty("rms_pull", std::to_string(rms) + " " + std::to_string(rms_independent));
    EXPECT_GT(rms, 0.8) << "the correlated error is not too large";
    EXPECT_LT(rms, 1.2) << "nor too small";
    EXPECT_LT(rms_independent, 0.6) << "the independent sum overstates it";
}

TEST(Inversion, ACorrelationKnownAtOneBracketingPointOnlyNarrowsTheErrorPartly) {
    // The target falls between nu = 0.64 and 0.645 (Pi 0.01 and 0.0116 at Gamma = 1e-3): rho 0.9
    // at 0.64, unknown at 0.645. The reported correlation is unknown, and the error lies between
    // the independent one and the one with rho known at both points.
    const double target = std::exp(logPi(0.6425, 1e-3));
    ModelTable partial = correlatedTable(0.9);
    for (StatePoint& p : partial.points)
        if (std::abs(p.nu - 0.645) < 1e-9) p.sigma_pi_corr = std::nan("");
    const auto both = invertAtPressure(correlatedTable(0.9), target);
    const auto none = invertAtPressure(correlatedTable(std::nan("")), target);
    const auto half = invertAtPressure(partial, target);
    int checked = 0;
    for (std::size_t i = 0; i < half.size(); ++i) {
        if (half[i].gamma != 1e-3) continue;
        ASSERT_EQ(half[i].status, InversionStatus::Ok);
        ASSERT_GT(half[i].nu, 0.64);
        ASSERT_LT(half[i].nu, 0.645);
        EXPECT_TRUE(std::isnan(half[i].sigma_pi_corr));
        EXPECT_GT(half[i].friction_err, both[i].friction_err);
        EXPECT_LT(half[i].friction_err, none[i].friction_err);
        ++checked;
    }
    EXPECT_EQ(checked, 1);
}

namespace {

// A steep ln Pi(nu) near jamming, as at the slowest rates: ln Pi = -3 ln((0.6475 - nu) / 0.01) -
// 9 on nu = 0.62 .. 0.645 (0.005 apart), at one Gamma, with errors of 1e-6 so that the
// interpolation is all that is left. ln Sigma = ln Pi + ln mu(nu), sigma/p = mu.
ModelTable steepTable(double (*log_mu)(double)) {
    ModelTable t;
    t.model = {"linear", 1728, 1.0, 0.05};
    for (int i = 0; i <= 5; ++i) {
        StatePoint p;
        p.nu = 0.62 + 0.005 * i;
        p.gamma = 1e-5;
        p.pi.value = std::exp(-3.0 * std::log((0.6475 - p.nu) / 0.01) - 9.0);
        p.pi.error = 1e-6 * p.pi.value;
        p.sigma.value = p.pi.value * std::exp(log_mu(p.nu));
        p.sigma.error = 1e-6 * p.sigma.value;
        t.points.push_back(p);
    }
    return t;
}

double steepNu(double pi) {
    return 0.6475 - 0.01 * std::exp(-(std::log(pi) + 9.0) / 3.0);
}

} // namespace

TEST(Inversion, WhereSigmaOverPIsAPowerOfPiNuStarsBendIsNotCountedTwiceInItsError) {
    // sigma/p = mu(I) ~ I^(1/5) at one Gamma is mu ~ Pi^(-1/10): ln mu = -0.1 ln Pi + const, and
    // with the opposite sign, +0.1. The cubic commutes with affine maps, so sigma/p is exact though
    // nu* is not. The reported error carries nu*'s interpolation term (nu_err here; the
    // statistical errors are 1e-6) along the ratio's slope |M| = 0.1 P, with the ratio's own
    // cubic-against-line term in quadrature; carried along S = d ln Sigma/d nu = (1 -+ 0.1) P, as
    // it was, it was 9 (11) times the first.
    for (const double a : {-0.1, 0.1}) {
        const double log_mu0 = std::log(0.12);
        ModelTable t = steepTable([](double) { return 0.0; });
        for (StatePoint& p : t.points) {
            p.sigma.value = p.pi.value * std::exp(log_mu0 + a * (std::log(p.pi.value) + 9.0));
            p.sigma.error = 1e-6 * p.sigma.value;
        }
        for (double pi : {2e-4, 5e-4, 1e-3, 2e-3, 5e-3}) {
            const auto pts = invertAtPressure(t, pi);
            ASSERT_EQ(pts.size(), 1u);
            const InversionPoint& p = pts[0];
            ASSERT_EQ(p.status, InversionStatus::Ok) << pi;
            EXPECT_NEAR(p.friction / std::exp(log_mu0 + a * (std::log(pi) + 9.0)), 1.0, 1e-9);
            EXPECT_GT(std::abs(p.nu - steepNu(pi)), 1e-6) << "nu* itself is not exact at " << pi;
            const double big_p = 3.0 / (0.6475 - p.nu); // d ln Pi / d nu
            const double m_term = 0.1 * big_p * p.nu_err, old_term = (1 + a) * big_p * p.nu_err;
            const double rel = p.friction_err / p.friction;
            EXPECT_GT(rel, 0.99 * m_term) << "a " << a << ", Pi* " << pi;
            EXPECT_LT(rel, 2.0 * m_term) << "a " << a << ", Pi* " << pi;
            EXPECT_LT(rel, 0.25 * old_term) << "a " << a << ", Pi* " << pi;
        }
    }
}

TEST(Inversion, TheInterpolationTermOfSigmaOverPIsOfTheSizeOfItsError) {
    // mu falls with nu at a curvature that bends the (ln Pi, ln mu) curve: ln mu = ln 0.2 - 600
    // (nu - 0.62)^2 (mu 0.2 at 0.62, 0.137 at 0.645). Over 60 targets on the grid, the reported
    // error (interpolation only) must be of the size of the true error of ln(sigma/p): in RMS
    // within a factor 2 either way (1.21 here), and nowhere above 2.5 times the term (2.1 at most
    // here, on the last interval, where nu*'s own term falls short).
    auto log_mu = [](double nu) { return std::log(0.2) - 600.0 * (nu - 0.62) * (nu - 0.62); };
    const ModelTable t = steepTable(log_mu);
    double err2 = 0, term2 = 0, worst = 0;
    const double lo = std::log(t.points.front().pi.value), hi = std::log(t.points.back().pi.value);
    for (int k = 1; k <= 60; ++k) {
        const double pi = std::exp(lo + (hi - lo) * (k - 0.5) / 60.0);
        const auto pts = invertAtPressure(t, pi);
        ASSERT_EQ(pts[0].status, InversionStatus::Ok);
        const double err = std::abs(std::log(pts[0].friction) - log_mu(steepNu(pi)));
        const double term = pts[0].friction_err / pts[0].friction;
        EXPECT_LT(err, 2.5 * term + 1e-5) << "Pi* " << pi;
        err2 += err * err, term2 += term * term;
        if (term > 0) worst = std::max(worst, err / term);
    }
    const double ratio = std::sqrt(err2 / term2);
    RecordProperty("rms_error_over_term", std::to_string(ratio));
    RecordProperty("worst_error_over_term", std::to_string(worst));
    EXPECT_GT(ratio, 0.5);
    EXPECT_LT(ratio, 2.0);
}

TEST(Inversion, TheCorrelationAtNuStarStaysBelowOneWhereTheErrorsChangeFastBetweenThePoints) {
    // The paper data's case at Pi* = 1.25e-3, Gamma = 10^-4.5: rho 0.996 at nu = 0.64 with errors
    // of 5.5% (Sigma) and 5.9% (Pi), 0.959 at 0.645 with 1.8% and 2.0%, nu* near 0.644. The
    // covariance interpolated like the errors exceeded the product of the interpolated errors
    // there, and the cap set rho to 1 (and the error of sigma/p to |e_s - (S/P) e_p|, 0.26%).
    // rho interpolated itself stays between the two.
    ModelTable t;
    t.model = {"linear", 1728, 1.0, 0.05};
    const double rel_s[] = {0.05, 0.0552, 0.0178}, rel_p[] = {0.055, 0.0588, 0.0202};
    const double rho[] = {0.99, 0.996, 0.959};
    for (int i = 0; i < 3; ++i) {
        StatePoint p;
        p.nu = 0.635 + 0.005 * i;
        p.gamma = 3.16e-5;
        p.pi.value = 3.0e-5 * std::pow(10.0, i);
        p.pi.error = rel_p[i] * p.pi.value;
        p.sigma.value = 0.15 * p.pi.value;
        p.sigma.error = rel_s[i] * p.sigma.value;
        p.sigma_pi_corr = rho[i];
        t.points.push_back(p);
    }
    const double target = 3.0e-4 * std::pow(10.0, 0.82); // ln Pi is linear in nu: nu* = 0.6441
    const auto pts = invertAtPressure(t, target);
    ASSERT_EQ(pts.size(), 1u);
    const InversionPoint& p = pts[0];
    ASSERT_EQ(p.status, InversionStatus::Ok);
    EXPECT_NEAR(p.nu, 0.6441, 1e-12);
    EXPECT_GT(p.sigma_pi_corr, 0.959);
    EXPECT_LT(p.sigma_pi_corr, 0.996);
    // sigma/p is exactly 0.15 (ln mu is flat, M = 0, S = P, and no interpolation term), and its
    // error the propagation with the errors and rho at nu*: e_s 2.454%, e_p 2.715%, rho 0.96566.
    EXPECT_NEAR(p.friction, 0.15, 1e-12);
    const double es = 0.18 * 0.0552 + 0.82 * 0.0178, ep = 0.18 * 0.0588 + 0.82 * 0.0202;
    const double r = 0.18 * 0.996 + 0.82 * 0.959;
    EXPECT_NEAR(p.sigma_pi_corr, r, 1e-12);
    EXPECT_NEAR(p.friction_err / p.friction, std::sqrt(es * es + ep * ep - 2 * r * es * ep), 1e-9);
    EXPECT_GT(p.friction_err / p.friction, 0.007);
}
