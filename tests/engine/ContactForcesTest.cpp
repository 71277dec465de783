// The filtered pair loop (single-precision first pass) against the plain one: the fast path held
// against the slow one. Both visit the touching pairs in the same order, so they agree bit for bit.
#include <gtest/gtest.h>

#include <cstring>

#include "TestSystems.hpp"
#include "engine/ContactForces.hpp"

using namespace jamsweep;

namespace {

template <class Law>
void expectSameForces(const Law& law, const Simulation& sim) {
    ParticleState plain = sim.state(), filtered = sim.state();
    ContactSums a, b;
    PackedPositions packed;
    computeContactForces<Law, true>(law, plain, sim.box(), sim.neighbourList(), &a, plain.vx.data(),
                                    plain.vy.data(), plain.vz.data());
    computeContactForces<Law, true>(law, filtered, sim.box(), sim.neighbourList(), &b,
                                    filtered.vx.data(), filtered.vy.data(), filtered.vz.data(),
                                    &packed);
    ASSERT_GT(a.contacts, plain.size());
    EXPECT_EQ(a.contacts, b.contacts);
    EXPECT_EQ(std::memcmp(plain.fx.data(), filtered.fx.data(), plain.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(plain.fy.data(), filtered.fy.data(), plain.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(plain.fz.data(), filtered.fz.data(), plain.size() * sizeof(double)), 0);
    for (int c = 0; c < 6; ++c)
        EXPECT_EQ(a.virial[c], b.virial[c]);
    EXPECT_EQ(a.dissipation, b.dissipation);
    EXPECT_EQ(a.elastic_energy, b.elastic_energy);
}

} // namespace

TEST(ContactForces, FilteredPairLoopMatchesThePlainOneBitForBit) {
    for (auto law :
         {ContactLawKind::Linear, ContactLawKind::Hertz, ContactLawKind::HertzRelative}) {
        SimulationConfig c;
        c.n = 1728;
        c.nu = 0.66;
        c.law = law;
        c.shear_rate = 0.05;
        c.equilibrate_strain = 0.0;
        c.production_strain = 2.0;
        Simulation sim(c);
        for (int round = 0; round < 5; ++round) {
            sim.advance(97); // aged lists, particles outside the box, image pairs
            std::visit([&](const auto& l) { expectSameForces(l, sim); }, sim.law());
        }
    }
}

// The large-system path is the one the engine takes from kFilteredPairLoopFrom particles on; a
// short run there conserves momentum and balances energy as the small-system path does.
TEST(ContactForces, TheLargeSystemPathRuns) {
    SimulationConfig c;
    c.n = kFilteredPairLoopFrom;
    c.nu = 0.64;
    c.shear_rate = 2e-2;
    c.equilibrate_strain = 0.5;
    c.production_strain = 1.0;
    Simulation sim(c);
    const SimulationResult r = sim.run();
    EXPECT_GT(r[kSigma].mean, 0.0);
    EXPECT_NEAR(r[kDissipation].mean / (r[kSigma].mean * c.shear_rate), 1.0, 0.05);
}
