// The same seed gives bitwise the same run; another seed gives another packing.
#include <gtest/gtest.h>

#include <cstring>

#include "TestSystems.hpp"

using namespace jamsweep;

namespace {

SimulationConfig smallRun(std::uint64_t seed) {
    SimulationConfig c;
    c.n = 256;
    c.nu = 0.63;
    c.shear_rate = 2e-2;
    c.equilibrate_strain = 0.5;
    c.production_strain = 1.0;
    c.seed = seed;
    return c;
}

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST(Determinism, SameSeedSameBits) {
    Simulation a(smallRun(4)), b(smallRun(4));
    const SimulationResult ra = a.run(), rb = b.run();
    for (int o = 0; o < kObservableCount; ++o) {
        EXPECT_TRUE(sameBits(ra.estimates[o].mean, rb.estimates[o].mean)) << kObservableNames[o];
        EXPECT_TRUE(sameBits(ra.estimates[o].error, rb.estimates[o].error)) << kObservableNames[o];
    }
    for (std::size_t i = 0; i < a.state().size(); ++i) {
        ASSERT_TRUE(sameBits(a.state().x[i], b.state().x[i]));
        ASSERT_TRUE(sameBits(a.state().vz[i], b.state().vz[i]));
    }
}

TEST(Determinism, SplittingARunIntoChunksChangesNothing) {
    Simulation a(smallRun(4)), b(smallRun(4));
    a.run();
    while (!b.finished())
        b.advance(123);
    for (int o = 0; o < kObservableCount; ++o)
        EXPECT_TRUE(sameBits(a.result().estimates[o].mean, b.result().estimates[o].mean));
}

TEST(Determinism, OtherSeedOtherPacking) {
    Simulation a(smallRun(4)), b(smallRun(5));
    EXPECT_FALSE(sameBits(a.state().x[0], b.state().x[0]));
}

// A run continued from a snapshot is bitwise the uninterrupted run: the basis of exact resume.
TEST(Determinism, ContinuingFromASnapshotIsBitwiseIdentical) {
    const SimulationConfig c = smallRun(8);
    Simulation whole(c);
    whole.run();
    Simulation first(c);
    first.advance(first.totalSteps() / 3 + 7);
    const SimulationSnapshot snap = first.snapshot();
    Simulation second(c, snap);
    EXPECT_EQ(second.step(), first.step());
    second.run();
    for (int o = 0; o < kObservableCount; ++o) {
        EXPECT_TRUE(sameBits(whole.result().estimates[o].mean, second.result().estimates[o].mean))
            << kObservableNames[o];
        EXPECT_TRUE(
            sameBits(whole.result().estimates[o].error, second.result().estimates[o].error));
    }
    for (std::size_t i = 0; i < whole.state().size(); ++i)
        ASSERT_TRUE(sameBits(whole.state().vx[i], second.state().vx[i]));
}

TEST(Determinism, ASnapshotOfAnotherSizeIsRefused) {
    Simulation a(smallRun(8));
    SimulationSnapshot snap = a.snapshot();
    SimulationConfig other = smallRun(8);
    other.n = 512;
    EXPECT_THROW(Simulation(other, snap), Error);
}
