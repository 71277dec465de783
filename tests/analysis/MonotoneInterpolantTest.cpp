// Monotone cubic interpolation: through the knots, no overshoot, exact on lines, invertible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/MonotoneInterpolant.hpp"
#include "engine/Error.hpp"

using namespace jamsweep;
using namespace jamsweep::analysis;

TEST(MonotoneInterpolant, PassesThroughKnotsAndIsExactOnALine) {
    const MonotoneInterpolant f({0.6, 0.62, 0.65, 0.7}, {1.0, 1.4, 2.0, 3.0});
    EXPECT_DOUBLE_EQ(f(0.62), 1.4);
    EXPECT_DOUBLE_EQ(f(0.65), 2.0);
    for (double x = 0.6; x <= 0.7; x += 0.003) {
        EXPECT_NEAR(f(x), 1.0 + 20.0 * (x - 0.6), 1e-12);
        EXPECT_NEAR(f.derivative(x), 20.0, 1e-9);
    }
}

TEST(MonotoneInterpolant, StepLikeDataDoNotOvershoot) {
    // A spline through these rings; the monotone interpolant stays inside each interval's values.
    const std::vector<double> x{0, 1, 2, 3, 4, 5}, y{0, 0.01, 0.02, 5, 5.01, 5.02};
    const MonotoneInterpolant f(x, y);
    double prev = -1;
    for (double t = 0; t <= 5.0; t += 0.01) {
        const double v = f(t);
        EXPECT_GE(v, prev - 1e-15);
        EXPECT_GE(v, -1e-15);
        EXPECT_LE(v, 5.02 + 1e-15);
        prev = v;
    }
}

TEST(MonotoneInterpolant, UnequalSpacingStaysMonotoneAndInsideEachInterval) {
    // Uneven knots (as a nu grid 0.005 apart near nu_c and 0.02 elsewhere) with a sharp rise: the
    // weighted harmonic-mean slopes must keep every interval inside its end values.
    const std::vector<double> x{0.60, 0.62, 0.63, 0.635, 0.64, 0.66, 0.68};
    const std::vector<double> y{-9.0, -8.9, -8.0, -6.0, -5.9, -5.8, -2.0};
    const MonotoneInterpolant f(x, y);
    double prev = -1e9;
    for (double t = 0.60; t <= 0.68; t += 1e-4) {
        const double v = f(t);
        EXPECT_GE(v, prev - 1e-12) << t;
        const auto hi = std::upper_bound(x.begin(), x.end(), t);
        if (hi != x.begin() && hi != x.end()) {
            EXPECT_GE(v, y[hi - x.begin() - 1] - 1e-12) << t;
            EXPECT_LE(v, y[hi - x.begin()] + 1e-12) << t;
        }
        prev = v;
    }
    EXPECT_NEAR(f.linear(0.6325), -7.0, 1e-12); // halfway between -8.0 and -6.0
}

TEST(MonotoneInterpolant, InverseUndoesTheInterpolation) {
    const MonotoneInterpolant f({0.60, 0.62, 0.63, 0.64, 0.66}, {-9.0, -7.5, -6.0, -5.2, -4.9});
    for (double x = 0.60; x <= 0.66; x += 0.0017)
        EXPECT_NEAR(f.inverse(f(x)), x, 1e-12);
}

TEST(MonotoneInterpolant, RefusesUnsortedOrTooFewPoints) {
    EXPECT_THROW(MonotoneInterpolant({1.0}, {1.0}), Error);
    EXPECT_THROW(MonotoneInterpolant({1.0, 1.0}, {1.0, 2.0}), Error);
    EXPECT_THROW(MonotoneInterpolant({2.0, 1.0}, {1.0, 2.0}), Error);
}

// The slopes at the knots, by hand. Inside: the weighted harmonic mean of Fritsch & Butland,
// (w0 + w1) / (w0/d0 + w1/d1) with w0 = 2 h1 + h0, w1 = h1 + 2 h0; on x = 0, 1, 3 and y = 0, 1, 5
// (secants 1 and 2, h = 1 and 2) that is 9 / (5 + 2) = 9/7 (the weights swapped would give
// 9/6.5). At the ends: the three-point formula, exact on a quadratic, limited as Moler's pchip.
TEST(MonotoneInterpolant, KnotSlopesAreTheHarmonicMeansInsideAndThreePointAtTheEnds) {
    const MonotoneInterpolant f({0.0, 1.0, 3.0}, {0.0, 1.0, 5.0});
    EXPECT_NEAR(f.derivative(1.0), 9.0 / 7.0, 1e-12);
    // y = (x + 1)^2 on uneven knots: the end formula gives 2 (x + 1) at both ends exactly (2 and
    // 6; with h0 and h1 swapped it would give 1.5 and 6.5).
    const MonotoneInterpolant q({0.0, 0.5, 1.5, 2.0}, {1.0, 2.25, 6.25, 9.0});
    EXPECT_NEAR(q.derivative(0.0), 2.0, 1e-12);
    EXPECT_NEAR(q.derivative(2.0), 6.0, 1e-12);
    // The formula's sign against the end secant's: flat (secants 0.1 then 4.9).
    EXPECT_EQ(MonotoneInterpolant({0.0, 1.0, 2.0}, {0.0, 0.1, 5.0}).derivative(0.0), 0.0);
    // Data that turn (secants 1 then -11): at most 3 times the end secant.
    EXPECT_NEAR(MonotoneInterpolant({0.0, 1.0, 2.0}, {0.0, 1.0, -10.0}).derivative(0.0), 3.0,
                1e-12);
    // Two knots: the line.
    EXPECT_NEAR(MonotoneInterpolant({0.0, 2.0}, {1.0, 2.0}).derivative(0.0), 0.5, 1e-12);
}

// On a steep convex curve like ln Pi(nu) near jamming at a slow rate, the last interval is where
// the end slope matters: ln Pi = -3 ln(0.645 - nu) on knots 0.005 apart. With the end secant
// there, the inverse was 2.9e-4 off on [0.635, 0.640] (bench/inversion_leave_one_out.py's test
// curve); the three-point slope halves that (1.46e-4), and the cubic stays monotone.
TEST(MonotoneInterpolant, TheLastIntervalOfASteepConvexCurveIsFollowed) {
    auto curve = [](double nu) { return -3.0 * std::log((0.645 - nu) / 0.01); };
    std::vector<double> x, y;
    for (int k = 0; k <= 8; ++k)
        x.push_back(0.60 + 0.005 * k), y.push_back(curve(x.back()));
    const MonotoneInterpolant f(x, y);
    double worst = 0.0, prev = -1e300;
    for (double nu = 0.6351; nu < 0.6399; nu += 1e-4) {
        worst = std::max(worst, std::abs(f.inverse(curve(nu)) - nu));
        EXPECT_GT(f(nu), prev);
        prev = f(nu);
    }
    EXPECT_LT(worst, 2e-4);
}
