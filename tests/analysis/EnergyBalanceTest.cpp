// The energy-balance exponent and the dissipation identity on synthetic points.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/EnergyBalance.hpp"

using namespace jamsweep::analysis;

TEST(EnergyBalance, RecoversAKnownExponentOnTheTwoNuNearestNuC) {
    ModelTable t;
    t.model = {"linear", 1728, 1.0, 0.05};
    for (double nu : {0.62, 0.64, 0.645, 0.66})
        for (double gamma : {1e-5, 1e-4, 1e-3, 1e-2}) {
            StatePoint p;
            p.nu = nu;
            p.gamma = gamma;
            p.sigma = {0.1 * std::pow(gamma, 0.7), 1e-3 * std::pow(gamma, 0.7)};
            // nu T^1.5 = 0.5 (Sigma Gamma)^0.9 on the fitted fractions; far off elsewhere.
            const double exponent = (nu == 0.64 || nu == 0.645) ? 0.9 : 0.5;
            const double haff = 0.5 * std::pow(p.sigma.value * gamma, exponent);
            p.temperature.value = std::pow(haff / nu, 2.0 / 3.0);
            p.temperature.error = 0.002 * p.temperature.value;
            p.dissipation = {p.sigma.value * gamma * 1.001, p.sigma.value * gamma * 0.01};
            t.points.push_back(p);
        }
    const EnergyBalance eb = energyBalance(t, 0.643);
    ASSERT_TRUE(eb.found) << eb.problem;
    EXPECT_EQ(eb.fit_nus, (std::vector<double>{0.64, 0.645}));
    EXPECT_TRUE(eb.near_nu_c);
    EXPECT_EQ(eb.fit_points, 8);
    EXPECT_NEAR(eb.exponent, 0.9, 1e-9);
    EXPECT_NEAR(eb.prefactor, 0.5, 1e-9);
    EXPECT_NEAR(eb.identity_max_deviation, 0.001, 1e-9);
    // nu T^1.5 / (Sigma Gamma) = 0.5 (Sigma Gamma)^-0.1 with Sigma Gamma = 0.1 Gamma^1.7: largest
    // at the smallest Gamma, only over the fitted fractions (elsewhere the ratio is far larger).
    EXPECT_NEAR(eb.ratio_max, 0.5 * std::pow(0.1 * std::pow(1e-5, 1.7), -0.1), 1e-9);
    EXPECT_NEAR(eb.ratio_min, 0.5 * std::pow(0.1 * std::pow(1e-2, 1.7), -0.1), 1e-9);
    EXPECT_EQ(eb.points.size(), 16u);
    // Without nu_c every fraction is fitted, which is not the paper's near-nu_c quantity.
    const EnergyBalance all = energyBalance(t, std::nullopt);
    ASSERT_TRUE(all.found) << all.problem;
    EXPECT_FALSE(all.near_nu_c);
    EXPECT_EQ(all.fit_nus, (std::vector<double>{0.62, 0.64, 0.645, 0.66}));
    EXPECT_EQ(all.fit_points, 16);
}
