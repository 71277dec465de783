// Head-on collisions of two particles against the analytic solutions of the contact laws.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSystems.hpp"

using namespace jamsweep;

namespace {

struct Collision {
    double duration = 0.0;    // time with overlap > 0
    double restitution = 0.0; // -(relative velocity after)/(before)
};

Collision collide(ContactLawKind law, double eta, double radius, double speed, double dt) {
    auto [state, box] = test::headOnPair(radius, speed);
    SimulationConfig c;
    c.n = 2;
    c.law = law;
    c.eta = eta;
    c.dt = dt;
    c.shear_rate = 0.0;
    Simulation sim(c, state, box);
    Collision out;
    std::uint64_t in_contact = 0;
    bool touched = false;
    for (int k = 0; k < 10'000'000; ++k) {
        sim.advance(1);
        const ParticleState& s = sim.state();
        // the engine may reorder particles in memory: find them by their original index
        const std::size_t a = s.indexOf(0), b = s.indexOf(1);
        const double gap = (s.x[b] - s.x[a]) - (s.radius[a] + s.radius[b]);
        if (gap < 0.0) {
            touched = true;
            ++in_contact;
        } else if (touched) {
            break;
        }
    }
    const ParticleState& s = sim.state();
    out.duration = static_cast<double>(in_contact) * dt;
    out.restitution = (s.vx[s.indexOf(1)] - s.vx[s.indexOf(0)]) / speed;
    return out;
}

} // namespace

// Linear spring-dashpot, reduced mass 1/2: omega = sqrt(2k - eta^2), e = exp(-eta t_c), t_c =
// pi/omega.
TEST(LinearSpringDashpot, RestitutionMatchesTheAnalyticSolution) {
    for (double eta : {0.1, 0.5, 1.0}) {
        const double omega = std::sqrt(2.0 - eta * eta);
        const double tc = M_PI / omega;
        const double e = std::exp(-eta * tc);
        const Collision col = collide(ContactLawKind::Linear, eta, 0.5, 0.1, 1e-3);
        EXPECT_NEAR(col.restitution / e, 1.0, 2e-3) << "eta = " << eta;
        EXPECT_NEAR(col.duration, tc, 2e-3) << "eta = " << eta;
    }
}

// The dashpot prediction keeps the restitution accurate at the production time step too (2.3% at
// dt = 0.05, most of it from the last step of the contact, which the step grid cuts).
TEST(LinearSpringDashpot, RestitutionAtTheDefaultTimeStep) {
    const double eta = 0.5;
    const double e = std::exp(-eta * M_PI / std::sqrt(2.0 - eta * eta));
    const Collision col =
        collide(ContactLawKind::Linear, eta, 0.5, 0.1, defaultTimeStep(ContactLawKind::Linear));
    EXPECT_NEAR(col.restitution / e, 1.0, 0.03);
}

// Undamped Hertz: t_c = 2.9432 (m_eff / k)^{2/5} v^{-1/5}; the prefactor is
// 2 (5/4)^{2/5} (2/5) B(2/5, 1/2) for F = k delta^{3/2}.
TEST(HertzSpringDashpot, ContactDurationScalesAsSpeedToTheMinusOneFifth) {
    const double m_eff = 0.5;
    const double prefactor =
        2.0 * std::pow(1.25, 0.4) * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    for (double v : {0.01, 0.1, 1.0}) {
        const double expected = prefactor * std::pow(m_eff, 0.4) * std::pow(v, -0.2);
        const Collision col = collide(ContactLawKind::Hertz, 0.0, 0.5, v, 1e-3);
        EXPECT_NEAR(col.duration / expected, 1.0, 2e-3) << "v = " << v;
        EXPECT_NEAR(col.restitution, 1.0, 1e-4) << "elastic when eta = 0";
        EXPECT_NEAR(HertzSpringDashpot().contactTime(v, 1.0) / expected, 1.0, 1e-12);
    }
}

// The relative-overlap Hertz law is Hertz with stiffness k' / (r_i + r_j)^{3/2}.
TEST(HertzRelativeSpringDashpot, ContactDurationUsesTheRelativeStiffness) {
    const double radius = 0.35, v = 0.1; // the smallest particles, rsum = 0.7
    const double expected = HertzSpringDashpot::hertzContactTime(1.0 / std::pow(0.7, 1.5), v);
    const Collision col = collide(ContactLawKind::HertzRelative, 0.0, radius, v, 1e-3);
    EXPECT_NEAR(col.duration / expected, 1.0, 2e-3);
}

TEST(ContactLaw, ForcesAndEnergiesAreConsistent) {
    // F = dE/d(delta) for each law, by central differences.
    const LinearSpringDashpot lin;
    const HertzSpringDashpot hz;
    const HertzRelativeSpringDashpot hr;
    const double rsum = 0.85, h = 1e-6;
    for (double d : {1e-3, 1e-2, 0.05}) {
        EXPECT_NEAR((lin.elasticEnergy(d + h, rsum) - lin.elasticEnergy(d - h, rsum)) / (2 * h),
                    lin.elasticForce(d, rsum), 1e-8);
        EXPECT_NEAR((hz.elasticEnergy(d + h, rsum) - hz.elasticEnergy(d - h, rsum)) / (2 * h),
                    hz.elasticForce(d, rsum), 1e-8);
        EXPECT_NEAR((hr.elasticEnergy(d + h, rsum) - hr.elasticEnergy(d - h, rsum)) / (2 * h),
                    hr.elasticForce(d, rsum), 1e-8);
    }
    EXPECT_DOUBLE_EQ(hr.elasticForce(0.1, 0.8), std::pow(0.1 / 0.8, 1.5));
    EXPECT_DOUBLE_EQ(hz.elasticForce(0.04, 0.8), 0.008);
}

TEST(ContactLaw, ParsesNamesAndRejectsUnknownOnes) {
    EXPECT_EQ(parseLaw("linear"), ContactLawKind::Linear);
    EXPECT_EQ(parseLaw("hertz"), ContactLawKind::Hertz);
    EXPECT_EQ(parseLaw("hertz-relative"), ContactLawKind::HertzRelative);
    EXPECT_THROW(parseLaw("Hooke"), Error);
    for (auto k : {ContactLawKind::Linear, ContactLawKind::Hertz, ContactLawKind::HertzRelative})
        EXPECT_EQ(parseLaw(lawName(k)), k);
}
