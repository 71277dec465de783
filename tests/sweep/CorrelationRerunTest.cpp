// Which reruns fill-correlations --rerun picks (the Gamma floor, cheapest first, the budget), and
// how it runs them: in that order, aside until reproduced, resumable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>

#include "engine/Error.hpp"
#include "sweep/CorrelationRerun.hpp"
#include "sweep/TaskIdentity.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

RerunCandidate candidate(std::int64_t task, double gamma, double cost) {
    RerunCandidate c;
    c.task = task;
    c.spec.config.shear_rate = gamma;
    c.spec.cost = cost;
    return c;
}

std::vector<std::int64_t> tasks(const std::vector<RerunCandidate>& v) {
    std::vector<std::int64_t> out;
    for (const RerunCandidate& c : v)
        out.push_back(c.task);
    return out;
}

// A selection, field by field (designated initializers that leave fields out are warned about).
struct Select {
    RerunSelection s;
    Select& gammaMin(double v) {
        s.gamma_min = v;
        return *this;
    }
    Select& gammaMax(double v) {
        s.gamma_max = v;
        return *this;
    }
    Select& nuMin(double v) {
        s.nu_min = v;
        return *this;
    }
    Select& nuMax(double v) {
        s.nu_max = v;
        return *this;
    }
    Select& budget(double v) {
        s.max_cost = v;
        return *this;
    }
    operator const RerunSelection&() const { return s; }
};

} // namespace

TEST(CorrelationRerun, SelectsAboveTheGammaFloorCheapestFirstWithinTheBudget) {
    const std::vector<RerunCandidate> all = {candidate(1, 1e-4, 40.0), candidate(2, 1e-3, 4.0),
                                             candidate(3, 1e-2, 0.4), candidate(4, 1e-5, 400.0),
                                             candidate(5, 1e-3, 4.0)};
    EXPECT_EQ(tasks(selectReruns(all, {})), (std::vector<std::int64_t>{3, 2, 5, 1, 4}))
        << "no limit: all, cheapest first, ties in their order";
    EXPECT_EQ(tasks(selectReruns(all, Select().gammaMin(1e-3))),
              (std::vector<std::int64_t>{3, 2, 5}));
    // 8.4 fits 3, 2 and 5 exactly; 40 does not fit what is left, nor anything after it.
    EXPECT_EQ(tasks(selectReruns(all, Select().budget(8.4))), (std::vector<std::int64_t>{3, 2, 5}));
    // 41: 3 and 2 (4.4), then 5 (8.4); 1 (40) does not fit the 32.6 left.
    EXPECT_EQ(tasks(selectReruns(all, Select().budget(41.0))),
              (std::vector<std::int64_t>{3, 2, 5}));
    EXPECT_EQ(tasks(selectReruns(all, Select().budget(48.4))),
              (std::vector<std::int64_t>{3, 2, 5, 1}));
    EXPECT_TRUE(selectReruns(all, Select().gammaMin(0.1)).empty());
    EXPECT_TRUE(selectReruns(all, Select().budget(0.3)).empty());
}

TEST(CorrelationRerun, SelectsClosedRangesOfGammaAndNu) {
    auto at = [](std::int64_t task, double nu, double gamma, double cost) {
        RerunCandidate c = candidate(task, gamma, cost);
        c.spec.config.nu = nu;
        return c;
    };
    RerunCandidate pressure = at(6, 0.0, 1e-4, 5.0);
    pressure.spec.config.ensemble = Ensemble::ConstantPressure;
    pressure.spec.config.pi_target = 1.25e-3;
    const std::vector<RerunCandidate> all = {at(1, 0.63, 1e-4, 4.0),    at(2, 0.635, 1e-4, 4.0),
                                             at(3, 0.64, 1e-4, 4.0),    at(4, 0.645, 1e-4, 4.0),
                                             at(5, 0.64, 3.16e-5, 9.0), pressure};
    // The bounds are closed: 0.635 and 0.64 are in [0.635, 0.64]; the pressure task has no set nu.
    EXPECT_EQ(tasks(selectReruns(all, Select().nuMin(0.635).nuMax(0.64))),
              (std::vector<std::int64_t>{2, 3, 5}));
    EXPECT_EQ(tasks(selectReruns(all, Select().nuMin(0.64))), (std::vector<std::int64_t>{3, 4, 5}));
    EXPECT_EQ(tasks(selectReruns(all, Select().nuMax(0.63))), (std::vector<std::int64_t>{1}));
    // Gamma alone keeps it; [1e-4, 1e-4] is the one rate.
    EXPECT_EQ(tasks(selectReruns(all, Select().gammaMin(1e-4).gammaMax(1e-4))),
              (std::vector<std::int64_t>{1, 2, 3, 4, 6}));
    EXPECT_EQ(tasks(selectReruns(all, Select().gammaMax(5e-5))), (std::vector<std::int64_t>{5}));
    EXPECT_EQ(tasks(selectReruns(all, Select().gammaMax(1e-4).nuMin(0.64).budget(9.0))),
              (std::vector<std::int64_t>{3, 4}))
        << "in range, cheapest first, within the budget";
    // An empty range is bad input, not an empty list.
    EXPECT_THROW(selectReruns(all, Select().gammaMin(1e-3).gammaMax(1e-4)), Error);
    try {
        selectReruns(all, Select().nuMin(0.65).nuMax(0.64));
        ADD_FAILURE() << "an empty nu range was taken";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        EXPECT_STREQ(e.what(),
                     "nu_min 0.65 is above nu_max 0.64: the range is empty, nothing to rerun");
    }
    // Not a number, not positive, or nu above 1: refused, naming the bound.
    for (const RerunSelection& bad :
         {RerunSelection(Select().nuMin(std::nan(""))), RerunSelection(Select().gammaMax(0.0)),
          RerunSelection(Select().gammaMin(-1e-4)), RerunSelection(Select().nuMax(64.0)),
          RerunSelection(Select().gammaMax(INFINITY))})
        EXPECT_THROW(selectReruns(all, bad), Error);
    EXPECT_THROW(validateSelection(Select().nuMax(64.0)), Error);
    // A bound typed from the plan's 6 digits selects its task: 10^-3.5 printed as 0.000316228.
    const std::vector<RerunCandidate> log_grid = {at(7, 0.635, std::pow(10.0, -3.5), 1.0),
                                                  at(8, 0.63625, 1e-3, 1.0)};
    EXPECT_EQ(tasks(selectReruns(log_grid, Select().gammaMax(0.000316228))),
              (std::vector<std::int64_t>{7}));
    EXPECT_EQ(tasks(selectReruns(log_grid, Select().gammaMin(0.000316228))),
              (std::vector<std::int64_t>{7, 8}));
    EXPECT_EQ(tasks(selectReruns(log_grid, Select().nuMin(0.63625))),
              (std::vector<std::int64_t>{8}));
    // ... but not the next grid point: 10^-3.5 (1 + 1e-4) is out.
    EXPECT_TRUE(
        selectReruns(log_grid, Select().gammaMin(std::pow(10.0, -3.5) * 1.0001).gammaMax(9.99e-4))
            .empty());
}

TEST(CorrelationRerun, ThreadsBelowOneAreRefused) {
    EXPECT_THROW(rerunTasks({}, "/nonexistent", 0, TaskRunOptions{}, nullptr), Error);
}

namespace {

// A task of a fraction of a second: N = 64 at nu = 0.6, Gamma = 0.01.
TaskSpec tinyTask(std::uint64_t seed, double production_strain) {
    TaskSpec spec;
    SimulationConfig& c = spec.config;
    c.n = 64;
    c.nu = 0.6;
    c.shear_rate = 1e-2;
    c.seed = seed;
    c.equilibrate_strain = 0.5;
    c.production_strain = production_strain;
    c.dt = effectiveTimeStep(c);
    const TaskIdentity id = taskIdentity(c);
    spec.key = id.key;
    spec.hash = id.hash;
    spec.run_file = id.hash + ".h5";
    spec.cost = static_cast<double>(c.n) * (c.equilibrate_strain + c.production_strain) /
                (c.shear_rate * *c.dt);
    return spec;
}

// The candidate as a database would hold it: the task run once elsewhere, its result recorded.
RerunCandidate recorded(const TaskSpec& spec, const fs::path& dir, std::int64_t task) {
    const TaskOutcome first = runTask(spec, dir / ("first-" + spec.run_file), {});
    EXPECT_EQ(first.kind, TaskOutcome::Kind::Done) << first.error;
    RerunCandidate c;
    c.task = task;
    c.spec = spec;
    c.recorded = {task, first.result[kSigma].mean, first.result[kPi].mean,
                  first.result[kSigma].error, first.result[kPi].error};
    fs::remove(dir / ("first-" + spec.run_file));
    return c;
}

fs::path freshDir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("jamsweep-rerun-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

} // namespace

TEST(CorrelationRerun, AnInterruptedRerunKeepsItsCheckpointAsideAndTheNextOneFinishesIt) {
    const fs::path d = freshDir("resume");
    const RerunCandidate c = recorded(tinyTask(1, 10.0), d, 1); // three chunks of steps
    std::atomic<bool> stop{false};
    TaskRunOptions options;
    options.checkpoint_interval_s = 0.0; // a checkpoint at every chunk
    options.stop = &stop;
    options.progress = [&](double, double) { stop = true; }; // stop after the first chunk
    auto out = rerunTasks({c}, d, 1, options, nullptr);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].kind, RerunOutcome::Kind::Interrupted);
    EXPECT_TRUE(fs::exists(rerunPath(d / c.spec.run_file)));
    EXPECT_FALSE(fs::exists(d / c.spec.run_file)) << "only a reproduced run takes the name";
    stop = false;
    options.progress = nullptr;
    out = rerunTasks({c}, d, 1, options, nullptr);
    EXPECT_EQ(out[0].kind, RerunOutcome::Kind::Reproduced);
    EXPECT_FALSE(fs::exists(rerunPath(d / c.spec.run_file)));
    const RunFileContents file = RunFile::read(d / c.spec.run_file);
    ASSERT_TRUE(file.checkpoint.has_value());
    EXPECT_EQ(file.checkpoint->stats[kSigma][0].mean, c.recorded.sigma);
    fs::remove_all(d);
}

TEST(CorrelationRerun, ARerunThatDiffersLeavesNothing) {
    const fs::path d = freshDir("differs");
    RerunCandidate c = recorded(tinyTask(2, 1.0), d, 1);
    RerunCandidate other_error = c;
    c.recorded.sigma = std::nextafter(c.recorded.sigma, 1.0);         // one ulp off
    other_error.recorded.pi_err = *other_error.recorded.pi_err * 1.5; // another error rule's
    const auto out = rerunTasks({c}, d, 1, {}, nullptr);
    EXPECT_EQ(out[0].kind, RerunOutcome::Kind::Differs);
    EXPECT_FALSE(fs::exists(d / c.spec.run_file));
    EXPECT_FALSE(fs::exists(rerunPath(d / c.spec.run_file)));
    EXPECT_EQ(rerunTasks({other_error}, d, 1, {}, nullptr)[0].kind, RerunOutcome::Kind::Differs);
    EXPECT_FALSE(fs::exists(d / c.spec.run_file));
    fs::remove_all(d);
}

TEST(CorrelationRerun, WorkersTakeTheRerunsInTheOrderGiven) {
    // Four reruns on two workers; the first to finish stops the lot. The workers took the first
    // two, so the last two never start (had the range been halved, the second worker would have
    // begun with the third).
    const fs::path d = freshDir("order");
    std::vector<RerunCandidate> reruns;
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
        reruns.push_back(recorded(tinyTask(seed, 3.0), d, static_cast<std::int64_t>(seed)));
    std::atomic<bool> stop{false};
    TaskRunOptions options;
    options.stop = &stop;
    std::vector<std::int64_t> reported;
    const auto out =
        rerunTasks(reruns, d, 2, options, [&](const RerunCandidate& c, const RerunOutcome&) {
            reported.push_back(c.task);
            stop = true;
        });
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(out[2].kind, RerunOutcome::Kind::NotStarted);
    EXPECT_EQ(out[3].kind, RerunOutcome::Kind::NotStarted);
    EXPECT_NE(out[0].kind, RerunOutcome::Kind::NotStarted);
    EXPECT_EQ(reported.size(), 4u) << "every rerun is reported, the ones not started too";
    fs::remove_all(d);
}
