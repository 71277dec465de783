// The farm's messages survive encoding bit for bit (NaN payloads, -0.0, strings with NUL bytes),
// and a damaged message is refused rather than misread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/Error.hpp"
#include "sweep/FarmMessage.hpp"

using namespace jamsweep;

namespace {

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

double nanWithPayload() {
    std::uint64_t bits = 0x7ff800000000beefULL;
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
}

OutcomeMessage sampleOutcome() {
    OutcomeMessage m;
    m.task_id = 42;
    TaskOutcome& o = m.outcome;
    o.kind = TaskOutcome::Kind::Done;
    o.error = std::string("with\0nul", 8);
    o.wall_s = 1.25;
    o.cpu_s = 0.75;
    o.run_cpu_s = 1e4 / 3.0;
    o.resumed = true;
    o.resumed_from_version = "v0.1-3-gabc";
    o.resumed_step = 123456789012345ULL;
    o.result.sigma_pi_correlation = 0.8123456789012345;
    for (std::size_t i = 0; i < o.result.estimates.size(); ++i) {
        Estimate& e = o.result.estimates[i];
        e.mean = 0.1 * static_cast<double>(i) + 1e-17;
        e.error = i == 2 ? nanWithPayload() : 1.0 / 3.0;
        e.effective_samples = -0.0;
        e.samples = 1000 + i;
        e.converged = i % 2 == 0;
    }
    o.result.strain = 5.0;
    o.result.steps = 99;
    o.result.wall_s = 2.5;
    o.result.preparation_s = 0.5;
    o.result.particle_steps_per_s = 2.79e7;
    o.result.neighbour_builds = 17;
    o.result.box_side = 11.5;
    o.result.dt = 0.05;
    o.result.sample_interval = 20;
    o.result.preparation = {321, 1e-9, 2e-4};
    return m;
}

} // namespace

TEST(FarmMessage, OutcomeRoundTripsBitForBit) {
    const OutcomeMessage a = sampleOutcome();
    const OutcomeMessage b = decodeOutcome(encode(a));
    EXPECT_EQ(b.task_id, a.task_id);
    EXPECT_EQ(b.outcome.kind, a.outcome.kind);
    EXPECT_EQ(b.outcome.error, a.outcome.error);
    EXPECT_TRUE(sameBits(b.outcome.wall_s, a.outcome.wall_s));
    EXPECT_TRUE(sameBits(b.outcome.cpu_s, a.outcome.cpu_s));
    ASSERT_TRUE(b.outcome.run_cpu_s.has_value());
    EXPECT_TRUE(sameBits(*b.outcome.run_cpu_s, *a.outcome.run_cpu_s));
    OutcomeMessage unknown = a;
    unknown.outcome.run_cpu_s.reset();
    EXPECT_FALSE(decodeOutcome(encode(unknown)).outcome.run_cpu_s.has_value());
    EXPECT_EQ(b.outcome.resumed, a.outcome.resumed);
    EXPECT_EQ(b.outcome.resumed_from_version, a.outcome.resumed_from_version);
    EXPECT_EQ(b.outcome.resumed_step, a.outcome.resumed_step);
    const SimulationResult &x = a.outcome.result, &y = b.outcome.result;
    for (std::size_t i = 0; i < x.estimates.size(); ++i) {
        EXPECT_TRUE(sameBits(y.estimates[i].mean, x.estimates[i].mean)) << i;
        EXPECT_TRUE(sameBits(y.estimates[i].error, x.estimates[i].error)) << i;
        EXPECT_TRUE(sameBits(y.estimates[i].effective_samples, x.estimates[i].effective_samples));
        EXPECT_EQ(y.estimates[i].samples, x.estimates[i].samples);
        EXPECT_EQ(y.estimates[i].converged, x.estimates[i].converged);
    }
    EXPECT_TRUE(std::signbit(y.estimates[0].effective_samples));
    for (auto [p, q] : {std::pair{x.strain, y.strain},
                        {x.wall_s, y.wall_s},
                        {x.preparation_s, y.preparation_s},
                        {x.particle_steps_per_s, y.particle_steps_per_s},
                        {x.box_side, y.box_side},
                        {x.dt, y.dt},
                        {x.preparation.max_force, y.preparation.max_force},
                        {x.preparation.max_overlap, y.preparation.max_overlap},
                        {x.sigma_pi_correlation, y.sigma_pi_correlation}})
        EXPECT_TRUE(sameBits(p, q));
    EXPECT_EQ(y.steps, x.steps);
    EXPECT_EQ(y.neighbour_builds, x.neighbour_builds);
    EXPECT_EQ(y.sample_interval, x.sample_interval);
    EXPECT_EQ(y.preparation.iterations, x.preparation.iterations);
    EXPECT_FALSE(y.nu.has_value());
    // A constant-pressure result carries its measured nu.
    OutcomeMessage cp = a;
    cp.outcome.result.nu = Estimate{0.6512345678901234, 2.5e-4, 31.5, 4096, false};
    const Estimate nu = *decodeOutcome(encode(cp)).outcome.result.nu;
    EXPECT_TRUE(sameBits(nu.mean, 0.6512345678901234));
    EXPECT_TRUE(sameBits(nu.error, 2.5e-4));
    EXPECT_TRUE(sameBits(nu.effective_samples, 31.5));
    EXPECT_EQ(nu.samples, 4096u);
    EXPECT_FALSE(nu.converged);
}

TEST(FarmMessage, AssignCarriesTheWholeTask) {
    AssignMessage a;
    a.task_id = 7;
    a.spec.key = "jamsweep-task-v1;law=hertz";
    a.spec.hash = "0123456789abcdef";
    a.spec.config.n = 1728;
    a.spec.config.law = ContactLawKind::HertzRelative;
    a.spec.config.eta = 0.5;
    a.spec.config.nu = 0.64;
    a.spec.config.shear_rate = std::pow(10.0, -2.5);
    a.spec.config.dt = 0.025;
    a.spec.config.seed = 3;
    a.spec.config.equilibrate_strain = 2.0;
    a.spec.config.production_strain = 5.0;
    a.spec.config.skin = 0.3;
    a.spec.config.sample_interval = 11;
    a.spec.cost = 1.5e9;
    a.spec.run_file = "0123456789abcdef.h5";
    a.run_file = "/shared/c.runs/0123456789abcdef.h5";
    a.checkpoint_interval_s = 30;
    const AssignMessage b = decodeAssign(encode(a));
    EXPECT_EQ(b.task_id, 7);
    EXPECT_EQ(b.spec.key, a.spec.key);
    EXPECT_EQ(b.spec.hash, a.spec.hash);
    EXPECT_EQ(b.spec.config.n, a.spec.config.n);
    EXPECT_EQ(b.spec.config.law, a.spec.config.law);
    EXPECT_TRUE(sameBits(b.spec.config.shear_rate, a.spec.config.shear_rate));
    ASSERT_TRUE(b.spec.config.dt.has_value());
    EXPECT_EQ(*b.spec.config.dt, 0.025);
    EXPECT_EQ(b.spec.config.seed, 3u);
    EXPECT_EQ(b.spec.config.skin, 0.3);
    EXPECT_EQ(b.spec.config.sample_interval, 11u);
    EXPECT_EQ(b.spec.config.eta, 0.5);
    EXPECT_EQ(b.spec.config.nu, 0.64);
    EXPECT_EQ(b.spec.config.equilibrate_strain, 2.0);
    EXPECT_EQ(b.spec.config.production_strain, 5.0);
    EXPECT_EQ(b.spec.cost, a.spec.cost);
    EXPECT_EQ(b.spec.run_file, a.spec.run_file);
    EXPECT_EQ(b.run_file, a.run_file);
    EXPECT_EQ(b.checkpoint_interval_s, 30.0);
    EXPECT_EQ(b.spec.config.ensemble, Ensemble::ConstantVolume);
    a.spec.config.dt.reset();
    EXPECT_FALSE(decodeAssign(encode(a)).spec.config.dt.has_value());
    a.spec.config.ensemble = Ensemble::ConstantPressure;
    a.spec.config.pi_target = 1.25e-3;
    a.spec.config.barostat_strain = 0.75;
    const AssignMessage c = decodeAssign(encode(a));
    EXPECT_EQ(c.spec.config.ensemble, Ensemble::ConstantPressure);
    EXPECT_EQ(c.spec.config.pi_target, 1.25e-3);
    EXPECT_EQ(c.spec.config.barostat_strain, 0.75);
}

TEST(FarmMessage, HelloAndHeartbeatRoundTrip) {
    const HelloMessage h = decodeHello(encode(HelloMessage{64, 4242, "node017", "v0.1"}));
    EXPECT_EQ(h.slots, 64);
    EXPECT_EQ(h.pid, 4242);
    EXPECT_EQ(h.host, "node017");
    EXPECT_EQ(h.code_version, "v0.1");
    HeartbeatMessage b;
    b.stopping = true;
    b.strain_done = {{3, 0.5}, {9, 6.75}};
    const HeartbeatMessage c = decodeHeartbeat(encode(b));
    EXPECT_TRUE(c.stopping);
    EXPECT_EQ(c.strain_done, b.strain_done);
    EXPECT_TRUE(decodeHeartbeat(encode(HeartbeatMessage{})).strain_done.empty());
}

TEST(FarmMessage, TruncatedOrOverlongMessagesAreRefused) {
    const FarmBytes good = encode(sampleOutcome());
    for (std::size_t cut : {std::size_t{0}, std::size_t{5}, good.size() / 2, good.size() - 1}) {
        const FarmBytes bad(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
        EXPECT_THROW(decodeOutcome(bad), Error) << cut;
    }
    FarmBytes longer = good;
    longer.push_back('x');
    EXPECT_THROW(decodeOutcome(longer), Error);
    // A string length that runs past the end.
    FarmBytes hello = encode(HelloMessage{1, 1, "h", "v"});
    hello[12] = static_cast<char>(0x7f);
    EXPECT_THROW(decodeHello(hello), Error);
}
