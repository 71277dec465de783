// In steady state the power put in at the Lees-Edwards boundaries, Sigma Gamma V, equals the
// dashpots' dissipation. The identity checks the stress sign, the image velocity shift and the
// dashpot together: flip any of them and it fails by 100% or more.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSystems.hpp"

using namespace jamsweep;

TEST(EnergyBalance, BoundaryPowerEqualsDissipation) {
    struct Point {
        double nu, gamma;
        ContactLawKind law;
    };
    for (const Point p :
         {Point{0.64, 1e-2, ContactLawKind::Linear}, Point{0.60, 3e-2, ContactLawKind::Linear},
          Point{0.66, 1e-2, ContactLawKind::Hertz}}) {
        SimulationConfig c;
        c.n = 500;
        c.nu = p.nu;
        c.shear_rate = p.gamma;
        c.law = p.law;
        c.equilibrate_strain = 1.0;
        c.production_strain = 6.0;
        c.seed = 11;
        Simulation sim(c);
        // The difference is sampled per sample, so its error bar is the tight one of the balance.
        BlockingAccumulator balance;
        sim.run([&](const Sample& smp, Phase phase) {
            if (phase == Phase::Production)
                balance.add(smp.values[kSigma] * p.gamma - smp.values[kDissipation]);
        });
        const SimulationResult r = sim.result();
        const Estimate diff = balance.estimate();
        const double power = r[kSigma].mean * p.gamma;
        EXPECT_GT(r[kSigma].mean, 0.0);
        EXPECT_GT(r[kDissipation].mean, 0.0);
        // within 4 error bars, and within 1% (the O(dt^2) integration error at dt = 0.05)
        EXPECT_LT(std::abs(diff.mean), std::max(4.0 * diff.error, 0.01 * power))
            << "nu " << p.nu << " Gamma " << p.gamma << ": power " << power << ", dissipation "
            << r[kDissipation].mean << ", difference " << diff.mean << " +- " << diff.error;
        EXPECT_LT(std::abs(diff.mean), 0.03 * power);
    }
}
