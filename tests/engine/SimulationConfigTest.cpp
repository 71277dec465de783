// Bad input is refused with a message that names the parameter.
#include <gtest/gtest.h>

#include <string>

#include "TestSystems.hpp"
#include "engine/Simulation.hpp"

using namespace jamsweep;

namespace {

std::string rejection(const SimulationConfig& c) {
    try {
        validate(c);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        return e.what();
    }
    return "";
}

} // namespace

TEST(SimulationConfig, DefaultsAreValid) {
    EXPECT_EQ(rejection(SimulationConfig{}), "");
}

TEST(SimulationConfig, RejectsBadValuesNamingThem) {
    auto with = [](auto edit) {
        SimulationConfig c;
        edit(c);
        return rejection(c);
    };
    EXPECT_NE(with([](auto& c) { c.nu = 0.0; }).find("nu"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.nu = -0.3; }).find("nu"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.nu = 0.75; }).find("nu"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.nu = std::nan(""); }).find("nu"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.shear_rate = 0.0; }).find("gamma"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.shear_rate = -1e-3; }).find("gamma"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.n = 1730; }).find("n must"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.n = 0; }).find("n must"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.dt = 0.0; }).find("dt"), std::string::npos);
    EXPECT_NE(with([](auto& c) { c.dt = -0.01; }).find("dt"), std::string::npos);
    // The message names the limit that binds: at eta = 1 the dashpot's 0.1, without damping
    // the contact time's tenth (0.222 at eta = 0 for the linear law).
    EXPECT_NE(with([](auto& c) { c.dt = 1.0; })
                  .find("above the dashpot's stability limit (law "
                        "linear with eta = 1 needs dt <= 0.1, 0.1 "
                        "/ eta)"),
              std::string::npos)
        << with([](auto& c) { c.dt = 1.0; });
    EXPECT_NE(with([](auto& c) {
                  c.dt = 1.0;
                  c.eta = 0.0;
              }).find("does not resolve a contact (law linear with eta = 0 needs dt <= 0.22"),
              std::string::npos)
        << with([](auto& c) {
               c.dt = 1.0;
               c.eta = 0.0;
           });
    EXPECT_NE(with([](auto& c) { c.production_strain = 1e-6; }).find("prod-strain"),
              std::string::npos);
    EXPECT_NE(with([](auto& c) { c.n = 8; }).find("too small"), std::string::npos);
}

TEST(SimulationConfig, TheLargestResolvedStepIsAccepted) {
    for (auto law :
         {ContactLawKind::Linear, ContactLawKind::Hertz, ContactLawKind::HertzRelative}) {
        SimulationConfig c;
        c.law = law;
        const double dt_max = maxResolvedTimeStep(c);
        EXPECT_GT(dt_max, defaultTimeStep(law)) << "the default must be resolved";
        c.dt = dt_max;
        EXPECT_EQ(rejection(c), "");
        c.dt = dt_max * 1.01;
        EXPECT_NE(rejection(c), "");
    }
}

// Strong damping limits the step on its own: at eta = 10 runs blow up from dt = 0.02 on (the
// dashpot relaxes relative velocities at eta/m_eff = 20 per unit time), so dt > 0.01 is refused.
TEST(SimulationConfig, StrongDampingNeedsASmallerStep) {
    SimulationConfig c;
    c.eta = 10.0;
    EXPECT_NE(rejection(c).find("dt"), std::string::npos);
    c.dt = 0.01;
    EXPECT_EQ(rejection(c), "");
    c.eta = 1.41; // close to critical damping of a pair, where the damped contact time diverges
    c.dt = 2.5;
    EXPECT_NE(rejection(c), "");
}

// With a step just inside the limit, strong damping runs stably.
TEST(Simulation, StrongDampingAtTheLimitDoesNotBlowUp) {
    SimulationConfig c;
    c.n = 256;
    c.nu = 0.64;
    c.eta = 10.0;
    c.shear_rate = 2e-2;
    c.equilibrate_strain = 0.2;
    c.production_strain = 0.5;
    c.dt = maxResolvedTimeStep(c);
    Simulation sim(c);
    const SimulationResult r = sim.run();
    EXPECT_GT(r[kSigma].mean, 0.0);
}

// A dilute box has far more cells than particles; their number is capped.
TEST(Simulation, DiluteBoxesRunInLittleMemory) {
    SimulationConfig c;
    c.n = 32;
    c.nu = 1e-6;
    c.shear_rate = 0.1;
    c.equilibrate_strain = 0.1;
    c.production_strain = 1.0;
    Simulation sim(c);
    EXPECT_NO_THROW(sim.run());
}

// A run that blows up is an error, never a result.
TEST(Simulation, BlowUpIsReportedNotAveraged) {
    SimulationConfig c;
    c.n = 256;
    c.shear_rate = 1e-2;
    c.eta = 0.0;
    c.dt = 2.0; // omega dt > 2: Verlet is unstable (validate() would refuse it; this bypasses it)
    c.production_strain = 3.0;
    c.sample_interval = 1;
    auto [state, still] = test::relaxedPacking(256, 0.66, 2);
    test::addRandomVelocities(state, 0.01, 3);
    Simulation sim(c, state, LeesEdwardsBox(still.lx(), still.ly(), still.lz(), c.shear_rate));
    try {
        sim.run();
        FAIL() << "expected the run to blow up";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::RunFailed);
        EXPECT_NE(std::string(e.what()).find("blew up"), std::string::npos);
    }
}

// A skin too small for the rate: one step moves a particle more than half of it, so the list
// cannot be kept complete. The run fails, and the message names the skin, not only dt.
TEST(Simulation, ASkinTooSmallForTheRateFailsNamingTheSkin) {
    SimulationConfig c;
    c.n = 64;
    c.nu = 0.64;
    c.shear_rate = 0.1;
    c.skin = 0.01;
    c.equilibrate_strain = 1.0;
    c.production_strain = 2.0;
    try {
        Simulation(c).run();
        FAIL() << "expected the run to fail";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::RunFailed);
        const std::string what = e.what();
        EXPECT_NE(what.find("more than half the skin (0.010000 a)"), std::string::npos) << what;
        EXPECT_NE(what.find("larger skin"), std::string::npos) << what;
    }
    c.skin = 0.2; // the same run with the default skin finishes
    EXPECT_NO_THROW(Simulation(c).run());
}
