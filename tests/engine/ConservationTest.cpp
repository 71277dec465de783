// Conservation laws of the unsheared system.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "TestSystems.hpp"

using namespace jamsweep;

namespace {

SimulationConfig unsheared(double eta, double dt) {
    SimulationConfig c;
    c.n = 432;
    c.eta = eta;
    c.dt = dt;
    c.shear_rate = 0.0;
    c.sample_interval = 1;
    return c;
}

double totalEnergy(const Sample& smp, const ParticleState& s) {
    return smp.values[kElasticEnergy] * s.size() + test::kineticEnergy(s);
}

} // namespace

// Velocity Verlet is symplectic: with eta = 0 the energy oscillates by O(dt^2) and does not drift.
// Stated tolerance: |E(t) - E(0)| < 1e-3 E(0) over 10^4 steps at dt = 0.05, for a jammed packing
// (nu = 0.66) with random velocities whose kinetic energy is comparable to the elastic energy.
TEST(Conservation, EnergyWithoutDampingOrShear) {
    for (auto law :
         {ContactLawKind::Linear, ContactLawKind::Hertz, ContactLawKind::HertzRelative}) {
        auto [state, box] = test::relaxedPacking(432, 0.66, 5, law);
        test::addRandomVelocities(state, 0.02, 9);
        SimulationConfig c = unsheared(0.0, 0.05);
        c.law = law;
        Simulation sim(c, state, box);
        double e0 = -1.0, max_dev = 0.0, u_mean = 0.0;
        int samples = 0;
        sim.advance(10'000, [&](const Sample& smp, Phase) {
            const double e = totalEnergy(smp, sim.state());
            if (e0 < 0) e0 = e;
            max_dev = std::max(max_dev, std::abs(e - e0));
            u_mean += smp.values[kElasticEnergy] * 432;
            ++samples;
        });
        EXPECT_EQ(samples, 10'000);
        EXPECT_GT(u_mean / samples, 0.05 * e0) << "the packing must be in contact";
        EXPECT_LT(max_dev / e0, 1e-3) << lawName(law);
    }
}

// Contact forces are pairwise opposite, so total momentum stays zero up to rounding, with or
// without dashpots.
TEST(Conservation, MomentumToRounding) {
    for (double eta : {0.0, 1.0}) {
        auto [state, box] = test::relaxedPacking(432, 0.66, 6);
        test::addRandomVelocities(state, 0.05, 10);
        Simulation sim(unsheared(eta, 0.05), state, box);
        double p_scale = 0.0;
        for (std::size_t i = 0; i < 432; ++i)
            p_scale += std::abs(sim.state().vx[i]);
        sim.advance(10'000);
        double px = 0, py = 0, pz = 0;
        const ParticleState& s = sim.state();
        for (std::size_t i = 0; i < s.size(); ++i)
            px += s.vx[i], py += s.vy[i], pz += s.vz[i];
        const double p = std::sqrt(px * px + py * py + pz * pz);
        EXPECT_LT(p, 1e-12 * 432) << "eta = " << eta << ", |P| = " << p;
        EXPECT_GT(p_scale, 1.0);
    }
}
