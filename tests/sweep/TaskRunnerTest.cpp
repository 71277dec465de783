// A constant-pressure task stopped mid-run and run again continues from its checkpoint (the
// barostat's state included) to bit for bit the result of an uninterrupted run; the CPU time of a
// run is carried over its checkpoints, also past a process that died after one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "sweep/TaskIdentity.hpp"
#include "sweep/TaskRunner.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

TaskSpec constantPressureTask() {
    TaskSpec spec;
    SimulationConfig& c = spec.config;
    c.n = 256;
    c.nu = 0.62;
    c.shear_rate = 1e-2;
    c.equilibrate_strain = 0.5;
    c.production_strain = 4.0;
    c.ensemble = Ensemble::ConstantPressure;
    c.pi_target = 0.015;
    c.dt = effectiveTimeStep(c);
    const TaskIdentity id = taskIdentity(c);
    spec.key = id.key;
    spec.hash = id.hash;
    spec.run_file = id.hash + ".h5";
    return spec;
}

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST(TaskRunner, AStoppedConstantPressureTaskResumesBitwise) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-taskrunner-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const TaskSpec spec = constantPressureTask();

    const TaskOutcome whole = runTask(spec, dir / "whole.h5", {});
    ASSERT_EQ(whole.kind, TaskOutcome::Kind::Done) << whole.error;
    ASSERT_TRUE(whole.result.nu.has_value());

    std::atomic<bool> stop{false};
    TaskRunOptions options;
    options.stop = &stop;
    options.progress = [&](double, double) { stop = true; }; // stop after the first chunk
    const TaskOutcome first = runTask(spec, dir / "split.h5", options);
    ASSERT_EQ(first.kind, TaskOutcome::Kind::Interrupted) << first.error;
    const RunFileContents file = RunFile::read(dir / "split.h5");
    ASSERT_TRUE(file.checkpoint.has_value());
    ASSERT_TRUE(file.checkpoint->barostat.has_value());
    ASSERT_FALSE(file.series.nu.empty());

    const TaskOutcome second = runTask(spec, dir / "split.h5", {});
    ASSERT_EQ(second.kind, TaskOutcome::Kind::Done) << second.error;
    EXPECT_TRUE(second.resumed);
    EXPECT_GT(second.resumed_step, 0u);
    EXPECT_EQ(second.result.steps, whole.result.steps);
    EXPECT_TRUE(sameBits(second.result.nu->mean, whole.result.nu->mean));
    EXPECT_TRUE(sameBits(second.result.nu->error, whole.result.nu->error))
        << second.result.nu->error << " " << whole.result.nu->error << " "
        << second.result.nu->samples << " " << whole.result.nu->samples;
    for (int o = 0; o < kObservableCount; ++o)
        EXPECT_TRUE(sameBits(second.result.estimates[o].mean, whole.result.estimates[o].mean))
            << kObservableNames[o];
    const RunParameters& p = RunFile::read(dir / "split.h5").parameters;
    ASSERT_NE(p.find("ensemble"), nullptr);
    EXPECT_EQ(std::get<std::string>(*p.find("ensemble")), "constant-pressure");
    fs::remove_all(dir);
}

namespace {

std::optional<double> carriedCpu(const fs::path& file) {
    const AttributeValue* v = RunFile::read(file).parameters.find(kRunCpuAttribute);
    if (!v || !std::get_if<double>(v)) return std::nullopt;
    return *std::get_if<double>(v);
}

} // namespace

TEST(TaskRunner, TheRunsCpuTimeIsCarriedOverItsCheckpoints) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-taskrunner-cpu-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const TaskSpec spec = constantPressureTask();

    // A checkpoint after every chunk; after the second chunk the file (holding the first chunk's
    // checkpoint) is copied away, as a process killed then would have left it; the run stops
    // after the third.
    std::atomic<bool> stop{false};
    TaskRunOptions options;
    options.stop = &stop;
    options.checkpoint_interval_s = 0.0;
    int chunks = 0;
    options.progress = [&](double, double) {
        if (++chunks == 2) fs::copy_file(dir / "a.h5", dir / "killed.h5");
        if (chunks == 3) stop = true;
    };
    const TaskOutcome first = runTask(spec, dir / "a.h5", options);
    ASSERT_EQ(first.kind, TaskOutcome::Kind::Interrupted) << first.error;
    ASSERT_TRUE(first.run_cpu_s.has_value());
    EXPECT_DOUBLE_EQ(*first.run_cpu_s, first.cpu_s); // it began the run
    const std::optional<double> at_stop = carriedCpu(dir / "a.h5");
    const std::optional<double> at_kill = carriedCpu(dir / "killed.h5");
    ASSERT_TRUE(at_stop && at_kill);
    EXPECT_GT(*at_kill, 0.0);
    EXPECT_LT(*at_kill, *at_stop);
    EXPECT_LE(*at_stop, first.cpu_s);

    // Resumed after the stop: this segment's CPU time on top of what the stop's checkpoint kept.
    const TaskOutcome after_stop = runTask(spec, dir / "a.h5", {});
    ASSERT_EQ(after_stop.kind, TaskOutcome::Kind::Done) << after_stop.error;
    ASSERT_TRUE(after_stop.resumed && after_stop.run_cpu_s);
    EXPECT_DOUBLE_EQ(*after_stop.run_cpu_s, *at_stop + after_stop.cpu_s);

    // Resumed after the "kill": the work after the first chunk is redone, and counted once.
    RunFileContents old = RunFile::read(dir / "killed.h5");
    const TaskOutcome after_kill = runTask(spec, dir / "killed.h5", {});
    ASSERT_EQ(after_kill.kind, TaskOutcome::Kind::Done) << after_kill.error;
    ASSERT_TRUE(after_kill.resumed && after_kill.run_cpu_s);
    EXPECT_DOUBLE_EQ(*after_kill.run_cpu_s, *at_kill + after_kill.cpu_s);

    // A checkpoint written without the attribute (an older build): the run's CPU time is unknown,
    // and stays so in the files written after it.
    RunParameters stripped;
    for (const auto& [key, value] : old.parameters.values)
        if (key != kRunCpuAttribute) stripped.set(key, value);
    stop = false;
    chunks = 0;
    options.progress = [&](double, double) { stop = ++chunks == 2; };
    RunFile::write(dir / "old.h5", stripped, old.series, &*old.checkpoint);
    const TaskOutcome from_old = runTask(spec, dir / "old.h5", options);
    ASSERT_EQ(from_old.kind, TaskOutcome::Kind::Interrupted) << from_old.error;
    EXPECT_TRUE(from_old.resumed);
    EXPECT_FALSE(from_old.run_cpu_s.has_value());
    EXPECT_FALSE(carriedCpu(dir / "old.h5").has_value());
    const TaskOutcome old_done = runTask(spec, dir / "old.h5", {});
    ASSERT_EQ(old_done.kind, TaskOutcome::Kind::Done) << old_done.error;
    EXPECT_FALSE(old_done.run_cpu_s.has_value());
    fs::remove_all(dir);
}

// A run continued from a checkpoint that lacks the Sigma-Pi co-moments (an older build wrote it)
// gets its correlation from the samples in its file, bitwise the uninterrupted run's; when the
// samples do not reproduce the run's accumulators, it stays unknown rather than wrong.
TEST(TaskRunner, ARunContinuedWithoutTheCoMomentsRecomputesItsCorrelationFromItsSamples) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-taskrunner-rho-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const TaskSpec spec = constantPressureTask();
    const TaskOutcome whole = runTask(spec, dir / "whole.h5", {});
    ASSERT_EQ(whole.kind, TaskOutcome::Kind::Done) << whole.error;
    ASSERT_TRUE(std::isfinite(whole.result.sigma_pi_correlation));

    std::atomic<bool> stop{false};
    TaskRunOptions options;
    options.stop = &stop;
    int chunks = 0;
    options.progress = [&](double, double) { stop = ++chunks == 3; }; // into production
    ASSERT_EQ(runTask(spec, dir / "split.h5", options).kind, TaskOutcome::Kind::Interrupted);
    RunFileContents file = RunFile::read(dir / "split.h5");
    ASSERT_TRUE(file.checkpoint && file.checkpoint->sigma_pi_comoment);
    ASSERT_GT(file.checkpoint->step, Simulation(spec.config).equilibrationStepCount());
    file.checkpoint->sigma_pi_comoment.reset();
    RunFile::write(dir / "old.h5", file.parameters, file.series, &*file.checkpoint);

    const TaskOutcome old = runTask(spec, dir / "old.h5", {});
    ASSERT_EQ(old.kind, TaskOutcome::Kind::Done) << old.error;
    EXPECT_TRUE(old.resumed);
    EXPECT_TRUE(sameBits(old.result.sigma_pi_correlation, whole.result.sigma_pi_correlation));

    // One production sample of Sigma altered in the file: the replay no longer matches.
    const std::size_t last = file.series.size() - 1;
    file.series.values[kSigma][last] *= 1.0 + 1e-12;
    RunFile::write(dir / "altered.h5", file.parameters, file.series, &*file.checkpoint);
    const TaskOutcome altered = runTask(spec, dir / "altered.h5", {});
    ASSERT_EQ(altered.kind, TaskOutcome::Kind::Done) << altered.error;
    EXPECT_TRUE(std::isnan(altered.result.sigma_pi_correlation));
    fs::remove_all(dir);
}
