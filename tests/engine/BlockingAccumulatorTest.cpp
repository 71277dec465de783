#include <gtest/gtest.h>

#include <cmath>

#include "engine/Random.hpp"
#include "engine/SteadyStateStats.hpp"

using namespace jamsweep;

// For an AR(1) series x_t = rho x_{t-1} + e_t the standard error of the mean is known exactly in
// the long-series limit: var(x)/n * (1 + rho)/(1 - rho).
TEST(BlockingAccumulator, RecoversTheErrorOfAnAutocorrelatedSeries) {
    const double rho = 0.9;
    const std::size_t n = 1 << 20;
    Random rng(7);
    BlockingAccumulator acc;
    double x = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
        // Box-Muller normal deviate
        const double u1 = rng.uniform() + 1e-300, u2 = rng.uniform();
        const double e = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
        x = rho * x + e;
        acc.add(1.0 + x);
    }
    const Estimate est = acc.estimate();
    const double var = 1.0 / (1.0 - rho * rho);
    const double exact = std::sqrt(var / n * (1.0 + rho) / (1.0 - rho));
    EXPECT_TRUE(est.converged);
    EXPECT_NEAR(est.error / exact, 1.0, 0.15);
    EXPECT_NEAR(est.mean, 1.0, 4.0 * exact);
    // the effective sample count is n (1 - rho)/(1 + rho) for AR(1)
    EXPECT_NEAR(est.effective_samples / (n * (1.0 - rho) / (1.0 + rho)), 1.0, 0.3);
}

TEST(BlockingAccumulator, UncorrelatedSeriesKeepsTheNaiveError) {
    const std::size_t n = 100000;
    Random rng(3);
    BlockingAccumulator acc;
    for (std::size_t t = 0; t < n; ++t)
        acc.add(rng.uniform());
    const Estimate est = acc.estimate();
    const double exact = std::sqrt(1.0 / 12.0 / n);
    EXPECT_NEAR(est.error / exact, 1.0, 0.1);
    EXPECT_NEAR(est.mean, 0.5, 5 * exact);
}

// A random walk is correlated over its whole length: no block size reaches the plateau, so the
// estimate is flagged and its error is the largest blocked one, far above the naive error.
TEST(BlockingAccumulator, ARandomWalkIsNotConverged) {
    Random rng(5);
    BlockingAccumulator acc;
    double x = 0.0;
    const int n = 4096;
    double sum = 0, sum2 = 0;
    for (int t = 0; t < n; ++t) {
        x += rng.uniform() - 0.5;
        acc.add(x);
        sum += x, sum2 += x * x;
    }
    const Estimate e = acc.estimate();
    const double naive = std::sqrt((sum2 / n - (sum / n) * (sum / n)) / (n - 1));
    EXPECT_FALSE(e.converged);
    EXPECT_GT(e.error, 5.0 * naive);
    EXPECT_LT(e.effective_samples, n / 25.0);
}
