// The MPI backend end to end, as on a cluster but on this machine: mpirun with a coordinator and
// two one-thread workers. The results must be bit for bit those of the run without MPI, also
// after a worker is killed mid-task or stops answering and the campaign is rerun.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>
#include <utility>
#include <vector>

#include "ProcessHelpers.hpp"
#include "store/ResultStore.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::slurp;
using test::waitExit;

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

// Eight short tasks at N = 256: the bitwise comparison.
const char* kSmall = R"toml(
[campaign]
name = "mpi-small"
[model]
n = 256
[run]
equilibrate_strain = 0.3
production_strain = 1.0
seeds = [1, 2]
[grid]
nu = [0.60, 0.65]
gamma = [5e-2, 2e-2]
)toml";

// Four constant-pressure tasks: the barostat's fields and the measured nu cross the farm too.
const char* kPressureCampaign = R"toml(
[campaign]
name = "mpi-pressure"
[model]
n = 256
[run]
ensemble = "constant-pressure"
equilibrate_strain = 0.3
production_strain = 1.0
[grid]
pi = [0.02, 0.01]
gamma = [3e-2, 1e-2]
)toml";

// Eight tasks of 0.4 to 1 s each on one core here, checkpointing often: the faults. The signals
// are sent on the first checkpoint, so about 0.1 s into the first tasks.
const char* kFaults = R"toml(
[campaign]
name = "mpi-faults"
[model]
n = 256
[run]
equilibrate_strain = 0.3
production_strain = 1.5
seeds = [1, 2]
checkpoint_interval_s = 0.1
[grid]
nu = [0.63, 0.65]
gamma = [4e-3, 2e-3]
)toml";

fs::path makeCampaign(const std::string& name, const char* text) {
    return test::campaignDir("mpi", name, text);
}

// Open MPI's mpirun: more ranks than cores, and root allowed (CI runs as root).
pid_t spawnMpi(const fs::path& dir, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {JAMSWEEP_MPIEXEC,
                                     "--oversubscribe",
                                     "--allow-run-as-root",
                                     "-n",
                                     "3",
                                     JAMSWEEP_BINARY,
                                     "run",
                                     (dir / "c.toml").string(),
                                     "--mpi",
                                     "--threads",
                                     "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::spawnProcess(args, dir / "log.txt");
}

int runWithoutMpi(const fs::path& dir, const char* threads) {
    return waitExit(test::spawnProcess(
        {JAMSWEEP_BINARY, "run", (dir / "c.toml").string(), "--threads", threads},
        dir / "log.txt"));
}

std::int64_t count(const fs::path& db, const std::string& where) {
    ResultStore store = ResultStore::openForReading(db);
    return store.database().queryInt("SELECT count(*) FROM tasks WHERE " + where);
}

// The pid a worker rank reports on startup, waiting for it up to 30 s; -1 if it never does.
pid_t workerPid(const fs::path& log, int rank) {
    const std::regex line("rank " + std::to_string(rank) +
                          " of 3 on .* \\(pid ([0-9]+)\\): worker");
    for (int i = 0; i < 3000; ++i) {
        std::smatch m;
        const std::string text = slurp(log);
        if (std::regex_search(text, m, line)) return static_cast<pid_t>(std::stoi(m[1]));
        std::this_thread::sleep_for(10ms);
    }
    return -1;
}

// Waits for the fault campaign's first checkpoint; if it never comes, ends the job (so that no
// mpirun is left behind) and says why.
::testing::AssertionResult waitForFirstCheckpoint(const fs::path& dir, pid_t job,
                                                  const std::string& campaign = "mpi-faults") {
    if (test::waitForRunFiles(dir / (campaign + ".runs"), 1)) return ::testing::AssertionSuccess();
    kill(job, SIGKILL);
    waitExit(job);
    return ::testing::AssertionFailure() << "no checkpoint came:\n" << slurp(dir / "log.txt");
}

const test::TaskResults& faultsReference() {
    static const auto ref = [] {
        const fs::path dir = makeCampaign("reference", kFaults);
        EXPECT_EQ(runWithoutMpi(dir, "2"), 0) << slurp(dir / "log.txt");
        return test::taskResults(dir / "mpi-faults.sqlite");
    }();
    return ref;
}

// A copy of a campaign text under another name and seeds: a second database for one job.
std::string renamed(const char* text, const std::string& from, const std::string& to,
                    const std::string& seeds) {
    return std::regex_replace(std::regex_replace(std::string(text), std::regex(from), to),
                              std::regex("seeds = \\[1, 2\\]"), "seeds = " + seeds);
}

// `run c.toml second.toml` (or, with second_first, `run second.toml c.toml`), under mpirun with 3
// ranks (one thread a worker) or on its own with `threads` threads; the second campaign's text is
// written beside c.toml first.
std::vector<std::string> twoCampaigns(const fs::path& dir, const std::string& second,
                                      const std::string& text, bool mpi, const char* threads,
                                      const std::vector<std::string>& extra = {},
                                      bool second_first = false) {
    std::ofstream(dir / second) << text;
    std::vector<std::string> args;
    if (mpi) args = {JAMSWEEP_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-n", "3"};
    std::string first_file = (dir / "c.toml").string(), second_file = (dir / second).string();
    if (second_first) std::swap(first_file, second_file);
    args.insert(args.end(), {JAMSWEEP_BINARY, "run", first_file, second_file, "--threads",
                             mpi ? "1" : threads});
    if (mpi) args.push_back("--mpi");
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

// Three short tasks for one one-slot worker: the stop that comes at the worst moment.
const char* kStopRace = R"toml(
[campaign]
name = "mpi-stop"
[model]
n = 256
[run]
equilibrate_strain = 0.2
production_strain = 0.5
seeds = [1, 2, 3]
[grid]
nu = [0.62]
gamma = [5e-2]
)toml";

// tests/sweep/FarmStopProbe.cpp under mpirun with 2 ranks; its stdout in dir/probe.txt.
int runStopProbe(const fs::path& dir, const char* mode) {
    const pid_t job =
        test::spawnProcess({JAMSWEEP_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-n", "2",
                            JAMSWEEP_STOP_PROBE, dir.string(), mode},
                           dir / "probe.txt");
    return waitExit(job);
}

std::size_t runFiles(const fs::path& runs) {
    std::size_t n = 0;
    if (fs::exists(runs))
        for (const auto& e : fs::directory_iterator(runs))
            n += e.path().extension() == ".h5" ? 1 : 0;
    return n;
}

} // namespace

TEST(MpiFarm, MatchesTheRunWithoutMpiBitForBit) {
    const fs::path plain = makeCampaign("plain", kSmall);
    ASSERT_EQ(runWithoutMpi(plain, "1"), 0) << slurp(plain / "log.txt");
    const fs::path mpi = makeCampaign("farm", kSmall);
    ASSERT_EQ(waitExit(spawnMpi(mpi)), 0) << slurp(mpi / "log.txt");
    const std::string log = slurp(mpi / "log.txt");
    EXPECT_NE(log.find("sweep efficiency"), std::string::npos) << log;
    // The workers' CPU time crosses the farm with their outcomes.
    std::smatch share;
    ASSERT_TRUE(std::regex_search(log, share, std::regex("CPU share ([0-9.]+)"))) << log;
    EXPECT_GT(std::stod(share[1]), 0.0) << log;
    EXPECT_NE(log.find("2 worker threads"), std::string::npos) << log;
    EXPECT_EQ(count(mpi / "mpi-small.sqlite", "status = 'done' AND attempts = 1"), 8);
    test::expectBitwiseEqual(test::taskResults(mpi / "mpi-small.sqlite"),
                             test::taskResults(plain / "mpi-small.sqlite"), 8);
    // A rerun of the finished campaign under MPI runs nothing and changes nothing.
    ASSERT_EQ(waitExit(spawnMpi(mpi)), 0) << slurp(mpi / "log.txt");
    EXPECT_EQ(count(mpi / "mpi-small.sqlite", "attempts = 1"), 8);
    // Rank 0 recorded the job as one process, with the ranks it had and the task slots of its
    // two one-thread workers, 2, which status's ETA takes (the rerun, which had nothing to do,
    // wrote no row).
    ResultStore store = ResultStore::openForReading(mpi / "mpi-small.sqlite");
    EXPECT_EQ(store.database().queryInt(
                  "SELECT count(*) FROM processes WHERE outcome = 'finished' AND threads = 2 AND "
                  "command LIKE 'jamsweep run %c.toml --mpi --threads 1 (3 ranks)'"),
              1);
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM processes"), 1);
}

TEST(MpiFarm, ConstantPressureTasksMatchTheRunWithoutMpiBitForBit) {
    const fs::path plain = makeCampaign("pressure-plain", kPressureCampaign);
    ASSERT_EQ(runWithoutMpi(plain, "1"), 0) << slurp(plain / "log.txt");
    const fs::path mpi = makeCampaign("pressure-farm", kPressureCampaign);
    ASSERT_EQ(waitExit(spawnMpi(mpi)), 0) << slurp(mpi / "log.txt");
    EXPECT_EQ(
        count(mpi / "mpi-pressure.sqlite", "status = 'done' AND ensemble = 'constant-pressure'"),
        4);
    test::expectBitwiseEqual(test::taskResults(mpi / "mpi-pressure.sqlite"),
                             test::taskResults(plain / "mpi-pressure.sqlite"), 4);
}

TEST(MpiFarm, WorkerKilledMidTaskThenRerunGivesIdenticalResults) {
    const auto& ref = faultsReference();
    const fs::path dir = makeCampaign("kill", kFaults);
    const pid_t job = spawnMpi(dir);
    const pid_t worker = workerPid(dir / "log.txt", 1);
    ASSERT_GT(worker, 0) << slurp(dir / "log.txt");
    ASSERT_TRUE(waitForFirstCheckpoint(dir, job));
    ASSERT_EQ(kill(worker, SIGKILL), 0);
    // Open MPI ends the whole job when a rank dies.
    EXPECT_NE(test::waitExitWithin(job, 60.0, dir / "log.txt"), 0) << slurp(dir / "log.txt");
    const fs::path db = dir / "mpi-faults.sqlite";
    EXPECT_GE(count(db, "status = 'running'"), 1) << "the killed worker held a task";
    EXPECT_LT(count(db, "status = 'done'"), 8);
    const std::string before = slurp(dir / "log.txt");
    ASSERT_EQ(waitExit(spawnMpi(dir)), 0) << slurp(dir / "log.txt");
    const std::string rerun = slurp(dir / "log.txt").substr(before.size());
    // The killed worker's task was left running, and the rerun took it back (from its last
    // checkpoint if it had written one: the kill may come during the task's preparation).
    std::smatch m;
    ASSERT_TRUE(
        std::regex_search(rerun, m, std::regex("([0-9]+) left running by a killed process")))
        << rerun;
    EXPECT_GE(std::stoi(m[1]), 1) << rerun;
    EXPECT_EQ(count(db, "status != 'done'"), 0);
    test::expectBitwiseEqual(test::taskResults(db), ref, 8);
}

TEST(MpiFarm, SilentWorkerIsGivenUpAndItsTasksResumeWithoutMpi) {
    const auto& ref = faultsReference();
    const fs::path dir = makeCampaign("silent", kFaults);
    const pid_t job = spawnMpi(dir, {"--heartbeat-timeout", "3"});
    const pid_t worker = workerPid(dir / "log.txt", 2);
    ASSERT_GT(worker, 0) << slurp(dir / "log.txt");
    ASSERT_TRUE(waitForFirstCheckpoint(dir, job));
    ASSERT_EQ(kill(worker, SIGSTOP), 0);
    const int code = test::waitExitWithin(job, 60.0, dir / "log.txt");
    kill(worker, SIGKILL); // if the job's end has not already taken it
    const std::string log = slurp(dir / "log.txt");
    EXPECT_NE(code, 0) << log;
    EXPECT_NE(log.find("has not answered"), std::string::npos) << log;
    EXPECT_NE(log.find("Rerun the same command"), std::string::npos) << log;
    // Its task is logged as lost with it, not as "checkpointed", which nobody knows it was.
    EXPECT_NE(log.find(": its worker stopped answering; pending again"), std::string::npos) << log;
    const fs::path db = dir / "mpi-faults.sqlite";
    // The silent worker's tasks were given back, not left running, and not run by the other.
    EXPECT_EQ(count(db, "status = 'running'"), 0);
    EXPECT_GE(count(db, "status = 'pending'"), 1);
    // The job's process row says it did not finish its work.
    {
        ResultStore store = ResultStore::openForReading(db);
        EXPECT_EQ(
            store.database().queryInt("SELECT count(*) FROM processes WHERE outcome = 'failed'"),
            1);
    }
    ASSERT_EQ(runWithoutMpi(dir, "2"), 0) << slurp(dir / "log.txt");
    test::expectBitwiseEqual(test::taskResults(db), ref, 8);
}

// Twelve tasks, each four times as long as the fault campaign's (0.5-1 s on an EPYC, about 4 s on
// the Xeon): the signal that mpirun passes on must reach the ranks while tasks still run, also on a
// loaded machine. With four tasks, a loaded EPYC finished all of them (1.2 s) before the forwarded
// SIGTERM arrived, leaving nothing to resume; twelve leave five rounds of two after the first.
const char* kLongTasks = R"toml(
[campaign]
name = "mpi-term"
[model]
n = 256
[run]
equilibrate_strain = 0.3
production_strain = 6.0
seeds = [1, 2, 3, 4, 5, 6]
checkpoint_interval_s = 0.1
[grid]
nu = [0.63]
gamma = [2e-3, 4e-3]
)toml";

TEST(MpiFarm, SigtermToMpirunCheckpointsAndTheRerunResumes) {
    const fs::path ref_dir = makeCampaign("term-reference", kLongTasks);
    ASSERT_EQ(runWithoutMpi(ref_dir, "2"), 0) << slurp(ref_dir / "log.txt");
    const auto ref = test::taskResults(ref_dir / "mpi-term.sqlite");
    const fs::path dir = makeCampaign("term", kLongTasks);
    const pid_t job = spawnMpi(dir);
    ASSERT_GT(workerPid(dir / "log.txt", 2), 0) << slurp(dir / "log.txt");
    ASSERT_TRUE(waitForFirstCheckpoint(dir, job, "mpi-term"));
    ASSERT_EQ(kill(job, SIGTERM), 0);
    EXPECT_NE(waitExit(job), 0);
    const std::string log = slurp(dir / "log.txt");
    // mpirun passes the signal on: the ranks checkpoint and rank 0 says how to resume.
    EXPECT_NE(log.find("stopping: checkpointing"), std::string::npos) << log;
    EXPECT_NE(log.find("Resume with"), std::string::npos) << log;
    const fs::path db = dir / "mpi-term.sqlite";
    EXPECT_EQ(count(db, "status = 'running'"), 0) << log;
    EXPECT_LT(count(db, "status = 'done'"), 12);
    EXPECT_NE(log.find("checkpointed"), std::string::npos) << log;
    ASSERT_EQ(waitExit(spawnMpi(dir)), 0) << slurp(dir / "log.txt");
    const std::string rerun = slurp(dir / "log.txt").substr(log.size());
    EXPECT_NE(rerun.find("resumed from a checkpoint"), std::string::npos) << rerun;
    test::expectBitwiseEqual(test::taskResults(db), ref, 12);
}

// Several databases in one job: their tasks share the workers, and each outcome lands in its own
// database, although the two databases number their tasks alike (1, 2, ...): the farm gives every
// task its own id on the wire. Bit for bit the run without MPI.
TEST(MpiFarm, SeveralDatabasesRunInOneJobEachTaskRecordedInItsOwn) {
    const std::string other = renamed(kSmall, "mpi-small", "other", "[3]");
    ASSERT_NE(other.find("seeds = [3]"), std::string::npos);
    auto both = [&](const fs::path& dir, bool mpi) {
        return waitExit(
            test::spawnProcess(twoCampaigns(dir, "other.toml", other, mpi, "1"), dir / "log.txt"));
    };
    const fs::path plain = makeCampaign("several-plain", kSmall);
    ASSERT_EQ(both(plain, false), 0) << slurp(plain / "log.txt");
    const fs::path farm = makeCampaign("several-farm", kSmall);
    ASSERT_EQ(both(farm, true), 0) << slurp(farm / "log.txt");
    const std::string log = slurp(farm / "log.txt");
    EXPECT_NE(log.find("[other]"), std::string::npos) << "log lines name the database:\n" << log;
    EXPECT_EQ(count(farm / "mpi-small.sqlite", "status = 'done' AND attempts = 1"), 8) << log;
    EXPECT_EQ(count(farm / "other.sqlite", "status = 'done' AND attempts = 1"), 4) << log;
    test::expectBitwiseEqual(test::taskResults(farm / "mpi-small.sqlite"),
                             test::taskResults(plain / "mpi-small.sqlite"), 8);
    test::expectBitwiseEqual(test::taskResults(farm / "other.sqlite"),
                             test::taskResults(plain / "other.sqlite"), 4);
}

// A worker lost while two databases run: the database whose task it held gets it back as pending
// (the wire id maps back to that database, not to the other's task of the same id), nothing is left
// running in either, and a rerun without MPI finishes both bit for bit as runs never interrupted.
// The second campaign is named first, so its tasks are the ones handed out first, and the worker is
// stopped at the first checkpoint of that campaign's: both workers then hold faults-b tasks, whose
// ids 1, 2, ... mpi-faults's tasks also have.
TEST(MpiFarm, SilentWorkerWithTwoDatabasesGivesItsTasksBackToTheirOwn) {
    const std::string second_text = renamed(kFaults, "mpi-faults", "faults-b", "[3, 4]");
    ASSERT_NE(second_text.find("seeds = [3, 4]"), std::string::npos);
    auto command = [&](const fs::path& dir, bool mpi) {
        return twoCampaigns(dir, "b.toml", second_text, mpi, "2",
                            mpi ? std::vector<std::string>{"--heartbeat-timeout", "3"}
                                : std::vector<std::string>{},
                            true);
    };
    const fs::path plain = makeCampaign("silent-two-plain", kFaults);
    ASSERT_EQ(waitExit(test::spawnProcess(command(plain, false), plain / "log.txt")), 0)
        << slurp(plain / "log.txt");
    const fs::path dir = makeCampaign("silent-two", kFaults);
    const pid_t job = test::spawnProcess(command(dir, true), dir / "log.txt");
    const pid_t worker = workerPid(dir / "log.txt", 2);
    ASSERT_GT(worker, 0) << slurp(dir / "log.txt");
    ASSERT_TRUE(waitForFirstCheckpoint(dir, job, "faults-b"));
    ASSERT_EQ(kill(worker, SIGSTOP), 0);
    const int code = test::waitExitWithin(job, 60.0, dir / "log.txt");
    kill(worker, SIGKILL);
    const std::string log = slurp(dir / "log.txt");
    EXPECT_NE(code, 0) << log;
    EXPECT_NE(log.find("has not answered"), std::string::npos) << log;
    const fs::path a = dir / "mpi-faults.sqlite", b = dir / "faults-b.sqlite";
    EXPECT_EQ(count(a, "status = 'running'"), 0) << log;
    EXPECT_EQ(count(b, "status = 'running'"), 0) << log;
    EXPECT_GE(count(b, "status = 'pending'"), 1) << log;
    ASSERT_EQ(waitExit(test::spawnProcess(command(dir, false), dir / "log.txt")), 0)
        << slurp(dir / "log.txt");
    test::expectBitwiseEqual(test::taskResults(a), test::taskResults(plain / "mpi-faults.sqlite"),
                             8);
    test::expectBitwiseEqual(test::taskResults(b), test::taskResults(plain / "faults-b.sqlite"), 8);
}

// A stop that comes while rank 0 handles an outcome (after its pass's first look at the flag)
// hands out nothing more: the freed slot stays empty, and the tasks not started stay untouched.
TEST(MpiFarm, NoTaskIsHandedOutAfterTheCoordinatorsStop) {
    const fs::path dir = makeCampaign("stop-coordinator", kStopRace);
    ASSERT_EQ(runStopProbe(dir, "coordinator"), 0) << slurp(dir / "probe.txt");
    const std::string out = slurp(dir / "probe.txt");
    EXPECT_NE(out.find("done 1 interrupted 0"), std::string::npos) << out;
    const fs::path db = dir / "probe.sqlite";
    EXPECT_EQ(count(db, "status = 'done' AND attempts = 1"), 1) << out;
    EXPECT_EQ(count(db, "status = 'pending' AND attempts = 0 AND started_at IS NULL"), 2) << out;
    EXPECT_EQ(runFiles(dir / "probe.runs"), 1u) << out;
}

// A worker whose own stop came before it read an assignment gives the task back untouched (no
// run file, nothing run), and rank 0 gives it nothing more.
TEST(MpiFarm, AWorkerStoppedBeforeItReadsAnAssignmentGivesTheTaskBackUntouched) {
    const fs::path dir = makeCampaign("stop-worker", kStopRace);
    ASSERT_EQ(runStopProbe(dir, "worker"), 0) << slurp(dir / "probe.txt");
    const std::string out = slurp(dir / "probe.txt");
    EXPECT_NE(out.find("ran 0"), std::string::npos) << out;
    EXPECT_NE(out.find("done 0 interrupted 1"), std::string::npos) << out;
    const fs::path db = dir / "probe.sqlite";
    EXPECT_EQ(count(db, "status = 'pending'"), 3) << out;
    EXPECT_EQ(count(db, "attempts = 1"), 1) << out;
    EXPECT_EQ(runFiles(dir / "probe.runs"), 0u) << out;
}

// Started by mpirun with two ranks but without --mpi, each rank would run the campaign on its own
// (one would fail on the database's lock and mpirun would end the other): refused before
// anything is written.
TEST(MpiFarm, RanksWithoutMpiAreRefusedBeforeAnythingIsWritten) {
    const fs::path dir = makeCampaign("no-mpi-flag", kStopRace);
    const pid_t job =
        test::spawnProcess({JAMSWEEP_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-n", "2",
                            JAMSWEEP_BINARY, "run", (dir / "c.toml").string()},
                           dir / "log.txt");
    EXPECT_NE(waitExit(job), 0);
    const std::string log = slurp(dir / "log.txt");
    EXPECT_NE(log.find("started as one of 2 MPI ranks (OMPI_COMM_WORLD_SIZE) without --mpi"),
              std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(dir / "mpi-stop.sqlite")) << log;
    // Said once, by rank 0: every rank has the same arguments.
    EXPECT_EQ(occurrences(log, "jamsweep: error:"), 1) << log;
}

// An error in the arguments is the same on every rank: rank 0 alone prints it, and every rank
// exits with its code.
TEST(MpiFarm, AnArgumentErrorIsPrintedOnceNotPerRank) {
    const fs::path dir = makeCampaign("bad-argument", kStopRace);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"run", "--bogus", "--mpi"},
          std::vector<std::string>{"run", (dir / "c.toml").string(), "--mpi", "--heartbeat-timeout",
                                   "-5"}}) {
        std::vector<std::string> command = {
            JAMSWEEP_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-n", "3", JAMSWEEP_BINARY};
        command.insert(command.end(), args.begin(), args.end());
        const fs::path log_file = dir / ("log-" + std::to_string(args.size()) + ".txt");
        const pid_t job = test::spawnProcess(command, log_file);
        EXPECT_NE(test::waitExitWithin(job, 60.0, log_file), 0);
        const std::string log = slurp(log_file);
        EXPECT_EQ(occurrences(log, "jamsweep: error:"), 1) << log;
        EXPECT_NE(log.find(args[1] == "--bogus" ? "not expected: --bogus"
                                                : "--heartbeat-timeout: must be a positive"),
                  std::string::npos)
            << log;
    }
    EXPECT_FALSE(fs::exists(dir / "mpi-stop.sqlite"));
}
