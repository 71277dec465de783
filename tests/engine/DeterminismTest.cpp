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

// A checkpoint that reads but is inconsistent (a damaged file) is refused with a storage error
// before the pair loop could index out of range: each edit below would otherwise be undefined
// behaviour. The unedited snapshot is taken.
TEST(Determinism, AnInconsistentSnapshotIsRefusedNotRun) {
    const SimulationConfig c = smallRun(8);
    Simulation a(c);
    a.advance(50);
    const SimulationSnapshot good = a.snapshot();
    ASSERT_NO_THROW(Simulation(c, good));
    ASSERT_FALSE(good.list_neighbours.empty());
    ASSERT_FALSE(good.list_image_pairs.empty()) << "a box of 256 has pairs through its faces";
    using Edit = void (*)(SimulationSnapshot&);
    const std::pair<const char*, Edit> edits[] = {
        {"a neighbour index out of range",
         [](SimulationSnapshot& s) {
             s.list_neighbours[0] = static_cast<std::uint32_t>(s.state.size());
         }},
        {"offsets that decrease",
         [](SimulationSnapshot& s) { s.list_start[1] = s.list_start[2] + 1; }},
        {"offsets that do not end at the neighbours",
         [](SimulationSnapshot& s) { s.list_start.back() += 1; }},
        {"an image pair out of range",
         [](SimulationSnapshot& s) { s.list_image_pairs[1] = 1u << 30; }},
        {"image pairs not triples", [](SimulationSnapshot& s) { s.list_image_pairs.push_back(0); }},
        {"ids not a permutation", [](SimulationSnapshot& s) { s.state.id[1] = s.state.id[0]; }},
        {"a short radius array", [](SimulationSnapshot& s) { s.state.radius.pop_back(); }},
    };
    for (const auto& [what, edit] : edits) {
        SimulationSnapshot bad = good;
        edit(bad);
        try {
            Simulation s(c, bad);
            ADD_FAILURE() << what << ": taken";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::Storage) << what << ": " << e.what();
        }
    }
}
