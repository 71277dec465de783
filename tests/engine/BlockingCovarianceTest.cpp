// The correlation of the errors of two means from joint blocking (engine/BlockingCovariance.hpp):
// its co-moments against a two-pass sum over explicit blocks, its correlation against series whose
// correlation of means is known and differs from the correlation of single samples, and the
// simulation's value against a replay of its own samples and across a snapshot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "TestSystems.hpp"
#include "engine/BlockingCovariance.hpp"
#include "engine/Random.hpp"

using namespace jamsweep;

namespace {

double normal(Random& rng) {
    const double u1 = rng.uniform() + 1e-300, u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Two series that share a slow AR(1) component s (coefficient 0.98, integrated autocorrelation
// time (1 + 0.98)/(1 - 0.98) = 99 samples) and carry independent white noise of the same variance
// as s: single samples correlate by var(s)/(var(s) + var(w)) = 0.50, but the slow part dominates
// the variance of the means, which correlate by 25.25 * 99 / (25.25 * 99 + 25.25) = 0.990.
struct SharedSlowPart {
    double a = 0.98;
    double noise_sd = std::sqrt(1.0 / (1.0 - 0.98 * 0.98));
    double meanCorrelation() const { return 99.0 / 100.0; }
    double sampleCorrelation() const { return 0.5; }
};

} // namespace

TEST(BlockingCovariance, CoMomentsEqualATwoPassSumOverTheBlocksOfEveryLevel) {
    Random rng(11);
    const std::size_t n = 1000; // not a power of two: levels end with a pending sample
    std::vector<double> x(n), y(n);
    BlockingAccumulator a, b;
    BlockingCovariance cov;
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = 3.0 + normal(rng);
        y[i] = 0.5 * x[i] + normal(rng);
        cov.add(a, b, x[i], y[i]);
    }
    ASSERT_EQ(cov.comoments().size(), a.levels().size());
    std::vector<double> bx = x, by = y;
    for (std::size_t k = 0; k < a.levels().size(); ++k) {
        ASSERT_EQ(a.levels()[k].count, bx.size());
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < bx.size(); ++i)
            mx += bx[i], my += by[i];
        mx /= static_cast<double>(bx.size()), my /= static_cast<double>(by.size());
        double c = 0;
        for (std::size_t i = 0; i < bx.size(); ++i)
            c += (bx[i] - mx) * (by[i] - my);
        EXPECT_NEAR(cov.comoments()[k], c, 1e-10 * (1.0 + std::abs(c))) << "level " << k;
        // the next level's blocks: pairs of this level's, a lone last one dropped
        std::vector<double> nx, ny;
        for (std::size_t i = 0; i + 1 < bx.size(); i += 2)
            nx.push_back(0.5 * (bx[i] + bx[i + 1])), ny.push_back(0.5 * (by[i] + by[i + 1]));
        bx = nx, by = ny;
    }
    // the accumulators fed through it hold exactly what plain add() would have given them
    BlockingAccumulator plain;
    for (double v : x)
        plain.add(v);
    EXPECT_TRUE(sameBits(plain.estimate().error, a.estimate().error));
}

TEST(BlockingCovariance, GivesTheCorrelationOfTheMeansNotThatOfSingleSamples) {
    const SharedSlowPart m;
    const std::size_t n = 1 << 16, series = 40;
    Random rng(5);
    double sum_rho = 0.0;
    std::vector<double> mean_x, mean_y;
    for (std::size_t r = 0; r < series; ++r) {
        BlockingAccumulator a, b;
        BlockingCovariance cov;
        double s = 0.0;
        for (std::size_t t = 0; t < n; ++t) {
            s = m.a * s + normal(rng);
            cov.add(a, b, s + m.noise_sd * normal(rng), s + m.noise_sd * normal(rng));
        }
        const double rho = cov.correlation(a, b);
        EXPECT_GT(rho, 0.9) << "series " << r << ": far above the samples' 0.5";
        sum_rho += rho;
        mean_x.push_back(a.estimate().mean), mean_y.push_back(b.estimate().mean);
    }
    // The mean over series, against the exact value (the scatter of one estimate is ~0.01).
    EXPECT_NEAR(sum_rho / series, m.meanCorrelation(), 0.01);
    // And against the correlation of the 40 pairs of means themselves (independent of blocking;
    // its own uncertainty is (1 - 0.99^2)/sqrt(40) = 0.003, so a few times that is allowed).
    double mx = 0, my = 0;
    for (std::size_t r = 0; r < series; ++r)
        mx += mean_x[r] / series, my += mean_y[r] / series;
    double cxy = 0, cxx = 0, cyy = 0;
    for (std::size_t r = 0; r < series; ++r) {
        cxy += (mean_x[r] - mx) * (mean_y[r] - my);
        cxx += (mean_x[r] - mx) * (mean_x[r] - mx), cyy += (mean_y[r] - my) * (mean_y[r] - my);
    }
    EXPECT_NEAR(cxy / std::sqrt(cxx * cyy), m.meanCorrelation(), 0.015);
    EXPECT_GT(m.meanCorrelation() - m.sampleCorrelation(), 0.4); // the test tells them apart
}

TEST(BlockingCovariance, IndependentSeriesGiveACorrelationNearZero) {
    Random rng(9);
    BlockingAccumulator a, b;
    BlockingCovariance cov;
    double s = 0, u = 0;
    for (std::size_t t = 0; t < (1u << 16); ++t) {
        s = 0.9 * s + normal(rng), u = 0.9 * u + normal(rng);
        cov.add(a, b, s, u);
    }
    EXPECT_NEAR(cov.correlation(a, b), 0.0, 0.3); // 1/sqrt(blocks) with >= 16 blocks
}

TEST(BlockingCovariance, IsUnknownWithTooFewSamplesOrAConstantSeries) {
    BlockingAccumulator a, b;
    BlockingCovariance cov;
    EXPECT_TRUE(std::isnan(cov.correlation(a, b)));
    Random rng(2);
    // Below 16 samples no level has the blocks an error needs (with two, rho would be +-1).
    for (int i = 0; i < 15; ++i) {
        cov.add(a, b, normal(rng), normal(rng));
        EXPECT_TRUE(std::isnan(cov.correlation(a, b))) << i + 1 << " samples";
    }
    cov.add(a, b, normal(rng), normal(rng));
    EXPECT_TRUE(std::isfinite(cov.correlation(a, b))) << "16 samples";
    BlockingAccumulator c, d;
    BlockingCovariance constant;
    for (int i = 0; i < 100; ++i)
        constant.add(c, d, 1.0, 2.0 + i);
    EXPECT_TRUE(std::isnan(constant.correlation(c, d))) << "x is constant";
}

TEST(BlockingCovariance, TakesTheCorrelationAtTheCoarserOfTheTwoErrorLevels) {
    // x is slow (AR(1) 0.995), y mostly white noise with a little of x: their errors come from
    // different levels, and the correlation must be the block means' at the coarser one.
    Random rng(4);
    BlockingAccumulator a, b;
    BlockingCovariance cov;
    double s = 0.0;
    for (std::size_t t = 0; t < (1u << 16); ++t) {
        s = 0.995 * s + normal(rng);
        cov.add(a, b, s, 0.05 * s + 3.0 * normal(rng));
    }
    const std::size_t ka = *a.errorLevel(), kb = *b.errorLevel();
    ASSERT_NE(ka, kb) << "the test needs two different levels";
    const std::size_t k = std::max(ka, kb);
    const double expected = cov.comoments()[k] / std::sqrt(a.levels()[k].m2 * b.levels()[k].m2);
    const std::size_t other = std::min(ka, kb);
    const double at_other =
        cov.comoments()[other] / std::sqrt(a.levels()[other].m2 * b.levels()[other].m2);
    EXPECT_EQ(cov.correlation(a, b), expected);
    EXPECT_GT(std::abs(expected - at_other), 0.05) << "the two levels tell apart";
}

namespace {

SimulationConfig smallRun() {
    SimulationConfig c;
    c.n = 256;
    c.nu = 0.64;
    c.shear_rate = 2e-2;
    c.equilibrate_strain = 0.5;
    c.production_strain = 2.0;
    c.seed = 3;
    return c;
}

} // namespace

TEST(BlockingCovariance, TheRunsCorrelationIsThatOfItsOwnProductionSamples) {
    const SimulationConfig c = smallRun();
    Simulation sim(c);
    BlockingAccumulator a, b;
    BlockingCovariance replay;
    sim.run([&](const Sample& s, Phase phase) {
        if (phase == Phase::Production) replay.add(a, b, s.values[kSigma], s.values[kPi]);
    });
    const SimulationResult r = sim.result();
    ASSERT_TRUE(std::isfinite(r.sigma_pi_correlation));
    EXPECT_TRUE(sameBits(r.sigma_pi_correlation, replay.correlation(a, b)));
    EXPECT_TRUE(sameBits(r[kSigma].error, a.estimate().error));
    // Sigma and Pi of a dense sheared packing rise and fall together (the contact network
    // carries both), so their errors correlate strongly.
    EXPECT_GT(r.sigma_pi_correlation, 0.5);
}

TEST(BlockingCovariance, SurvivesASnapshotAndIsUnknownAfterOneWithoutIt) {
    const SimulationConfig c = smallRun();
    Simulation whole(c);
    whole.run();
    Simulation first(c);
    first.advance(first.totalSteps() * 2 / 3); // well into production
    SimulationSnapshot snap = first.snapshot();
    ASSERT_TRUE(snap.sigma_pi_comoment.has_value());
    Simulation continued(c, snap);
    continued.run();
    EXPECT_TRUE(
        sameBits(continued.result().sigma_pi_correlation, whole.result().sigma_pi_correlation));
    // A checkpoint written before the co-moments were kept: the correlation is unknown, the rest
    // of the result as before.
    snap.sigma_pi_comoment.reset();
    Simulation old(c, snap);
    old.run();
    EXPECT_TRUE(std::isnan(old.result().sigma_pi_correlation));
    EXPECT_TRUE(sameBits(old.result()[kSigma].error, whole.result()[kSigma].error));
    // An old checkpoint taken before production began has nothing to miss: the correlation is
    // known, and bitwise the uninterrupted run's.
    Simulation early(c);
    early.advance(early.equilibrationStepCount() / 2);
    SimulationSnapshot before_production = early.snapshot();
    ASSERT_TRUE(before_production.stats[kSigma].empty());
    before_production.sigma_pi_comoment.reset();
    Simulation from_early(c, before_production);
    from_early.run();
    EXPECT_TRUE(
        sameBits(from_early.result().sigma_pi_correlation, whole.result().sigma_pi_correlation));
    // Co-moments that do not match the blocking levels are refused.
    snap.sigma_pi_comoment = std::vector<double>{1.0};
    EXPECT_THROW(Simulation(c, snap), Error);
}
