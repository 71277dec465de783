// End to end, as a user meets it: kill -9 or SIGTERM a campaign mid-run, rerun it, and get bit for
// bit the results of an uninterrupted run, with no row lost or doubled. Runs the real binary.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "ProcessHelpers.hpp"
#include "store/ProcessLog.hpp"
#include "store/ResultStore.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::slurp;
using test::waitExit;

namespace {

// Twelve tasks of 0.2 to 1 s each on one core here (6 CPU-s in all), checkpointing every 0.02 s,
// so that even on a machine several times faster a task is caught between checkpoints.
const char* kCampaign = R"toml(
[campaign]
name = "resume-test"
[model]
n = 256
[run]
equilibrate_strain = 0.3
production_strain = 1.5
seeds = [1, 2]
checkpoint_interval_s = 0.02
[grid]
nu = [0.63, 0.65]
gamma = [1e-2, 5e-3, 3e-3]
)toml";

fs::path makeCampaign(const std::string& name) {
    return test::campaignDir("resume", name, kCampaign);
}

pid_t spawnJamsweep(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> all = {JAMSWEEP_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    return test::spawnProcess(all, log);
}

int runToEnd(const fs::path& dir) {
    return waitExit(
        spawnJamsweep({"run", (dir / "c.toml").string(), "--threads", "2"}, dir / "log.txt"));
}

// Every result, after checking that all twelve tasks are done.
test::TaskResults results(const fs::path& db) {
    {
        ResultStore store = ResultStore::openForReading(db);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks"), 12);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks WHERE status != 'done'"),
                  0);
    }
    return test::taskResults(db);
}

// The outcome of each process that ran the database, in start order: "killed" for a row the next
// process closed at its last heartbeat, "open" for one nobody closed.
std::vector<std::string> processOutcomes(const fs::path& db) {
    ResultStore store = ResultStore::openForReading(db);
    std::vector<std::string> out;
    for (const ProcessEntry& p : listProcesses(store))
        out.push_back(p.outcome ? *p.outcome : p.ended_at ? "killed" : "open");
    return out;
}

void expectBitwiseEqual(const test::TaskResults& a, const test::TaskResults& b) {
    test::expectBitwiseEqual(a, b, 12);
}

const test::TaskResults& reference() {
    static const auto ref = [] {
        const fs::path dir = makeCampaign("reference");
        EXPECT_EQ(runToEnd(dir), 0) << slurp(dir / "log.txt");
        return results(dir / "resume-test.sqlite");
    }();
    return ref;
}

// A one-thread run of dir/c.toml (log dir/log1.txt), returned once it has written a checkpoint and
// so surely holds the campaign's lock; 0 if it never got there (it is killed then).
pid_t startLockHolder(const fs::path& dir) {
    const pid_t pid =
        spawnJamsweep({"run", (dir / "c.toml").string(), "--threads", "1"}, dir / "log1.txt");
    if (test::waitForRunFiles(dir / "resume-test.runs", 1)) return pid;
    kill(pid, SIGKILL);
    waitExit(pid);
    return 0;
}

} // namespace

TEST(Resume, KillNineAtSeveralMomentsThenRerunGivesIdenticalResults) {
    const auto& ref = reference();
    const fs::path dir = makeCampaign("kill");
    const fs::path runs = dir / "resume-test.runs";
    // Each kill comes once the run has made progress of its own: 1, 2, then 3 tasks more than
    // before have written their first checkpoint. The first kill lands in the first tasks.
    for (int more : {1, 2, 3}) {
        const int target = test::countRunFiles(runs) + more;
        const pid_t pid =
            spawnJamsweep({"run", (dir / "c.toml").string(), "--threads", "2"}, dir / "log.txt");
        const bool reached = test::waitForRunFiles(runs, target);
        kill(pid, SIGKILL); // also when the wait failed: no process is left behind
        EXPECT_EQ(waitExit(pid), 128 + SIGKILL) << slurp(dir / "log.txt");
        ASSERT_TRUE(reached) << slurp(dir / "log.txt");
    }
    const std::string log_before = slurp(dir / "log.txt");
    ASSERT_EQ(runToEnd(dir), 0) << slurp(dir / "log.txt");
    const std::string log = slurp(dir / "log.txt");
    EXPECT_NE(log.substr(log_before.size()).find("resumed from a checkpoint"), std::string::npos)
        << "at least one task must continue from a checkpoint:\n"
        << log;
    expectBitwiseEqual(results(dir / "resume-test.sqlite"), ref);
    {
        // The killed tasks' CPU time came back from their checkpoints: every task has one.
        ResultStore store = ResultStore::openForReading(dir / "resume-test.sqlite");
        EXPECT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM tasks WHERE cpu_s IS NULL OR NOT cpu_s > 0"),
                  0);
    }
    // a rerun of a finished campaign runs nothing
    EXPECT_EQ(runToEnd(dir), 0);
    expectBitwiseEqual(results(dir / "resume-test.sqlite"), ref);
    // Every process that ran tasks left its row: the three killed ones, closed by the next
    // process at their last heartbeat, then the one that finished; the rerun that had nothing to
    // do wrote none.
    EXPECT_EQ(processOutcomes(dir / "resume-test.sqlite"),
              (std::vector<std::string>{"killed", "killed", "killed", "finished"}));
}

TEST(Resume, SigtermCheckpointsAndSaysHowToResume) {
    const auto& ref = reference();
    const fs::path dir = makeCampaign("term");
    const pid_t pid =
        spawnJamsweep({"run", (dir / "c.toml").string(), "--threads", "2"}, dir / "log.txt");
    const bool reached = test::waitForRunFiles(dir / "resume-test.runs", 1);
    kill(pid, SIGTERM);
    const int code = waitExit(pid);
    const std::string log = slurp(dir / "log.txt");
    ASSERT_TRUE(reached) << log;
    EXPECT_EQ(code, 128 + SIGTERM) << log;
    EXPECT_NE(log.find("jamsweep resume"), std::string::npos) << log;
    // In a log every line carries its time: the summaries and the stop message too.
    {
        std::istringstream lines(log);
        const std::regex stamped(
            "^20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z .+");
        for (std::string line; std::getline(lines, line);)
            EXPECT_TRUE(std::regex_match(line, stamped)) << "[" << line << "]\n" << log;
    }
    // The running tasks were checkpointed at the stop, not left to finish.
    EXPECT_TRUE(std::regex_search(log, std::regex("saved  .*: checkpointed"))) << log;
    EXPECT_TRUE(
        std::regex_search(log, std::regex("interrupted: [1-9][0-9]* running tasks? checkpointed")))
        << log;
    // The first run went longest first, so the checkpointed tasks are the costly ones; resumed
    // shortest first on one thread, they must still come before every new task.
    const pid_t again = spawnJamsweep({"resume", (dir / "resume-test.sqlite").string(), "--order",
                                       "shortest-first", "--threads", "1"},
                                      dir / "log.txt");
    ASSERT_EQ(waitExit(again), 0) << slurp(dir / "log.txt");
    const std::string rerun = slurp(dir / "log.txt").substr(log.size());
    // Its summary counts the tasks it continues (it said "0 resumed from an interrupted process":
    // only the tasks a killed process left running counted).
    const std::regex saved_line("saved  .*: checkpointed");
    const auto saved = static_cast<std::size_t>(
        std::distance(std::sregex_iterator(log.begin(), log.end(), saved_line), {}));
    EXPECT_NE(rerun.find("to run (" + std::to_string(saved) +
                         " continue from a checkpoint, 0 left running by a killed process"),
              std::string::npos)
        << saved << " saved\n"
        << rerun;
    const std::size_t first_done = rerun.find("Z done ");
    ASSERT_NE(first_done, std::string::npos) << rerun;
    const std::string first_line =
        rerun.substr(first_done + 1, rerun.find('\n', first_done + 1) - first_done - 1);
    EXPECT_NE(first_line.find("resumed from a checkpoint"), std::string::npos) << rerun;
    expectBitwiseEqual(results(dir / "resume-test.sqlite"), ref);
    EXPECT_EQ(processOutcomes(dir / "resume-test.sqlite"),
              (std::vector<std::string>{"interrupted", "finished"}));
    ResultStore store = ResultStore::openForReading(dir / "resume-test.sqlite");
    EXPECT_EQ(store.database().queryInt(
                  "SELECT count(*) FROM processes WHERE command LIKE 'jamsweep resume "
                  "%resume-test.sqlite --order shortest-first --threads 1' AND threads = 1"),
              1);
}

TEST(Resume, ASecondProcessOnTheSameDatabaseIsRefused) {
    const fs::path dir = makeCampaign("two");
    const pid_t first = startLockHolder(dir);
    ASSERT_GT(first, 0) << slurp(dir / "log1.txt");
    const pid_t second = spawnJamsweep({"run", (dir / "c.toml").string()}, dir / "log2.txt");
    const int code = waitExit(second);
    EXPECT_NE(code, 0);
    EXPECT_NE(slurp(dir / "log2.txt").find("another jamsweep process"), std::string::npos)
        << slurp(dir / "log2.txt");
    kill(first, SIGKILL);
    waitExit(first);
}

// Two campaigns with a database each, run as one sweep (`run a.toml b.toml`): stopped with
// SIGTERM and resumed with one command over both databases, every result is bit for bit the one
// campaign's above, and each database records both processes.
TEST(Resume, SeveralCampaignsRunAsOneSweepAndResumeTogether) {
    const auto& ref = reference();
    const fs::path dir = makeCampaign("several");
    const std::string text = slurp(dir / "c.toml");
    auto variant = [&](const std::string& name, const std::string& nu) {
        std::string t = std::regex_replace(text, std::regex("resume-test"), name);
        t = std::regex_replace(t, std::regex("nu = \\[0.63, 0.65\\]"), "nu = [" + nu + "]");
        std::ofstream(dir / (name + ".toml")) << t;
        return (dir / (name + ".toml")).string();
    };
    const std::string a = variant("resume-a", "0.63"), b = variant("resume-b", "0.65");
    const pid_t pid = spawnJamsweep({"run", a, b, "--threads", "2"}, dir / "log.txt");
    // Longest first over both files, ties in the order named: a's slowest tasks start first.
    const bool reached = test::waitForRunFiles(dir / "resume-a.runs", 1);
    kill(pid, SIGTERM);
    const int code = waitExit(pid);
    const std::string log = slurp(dir / "log.txt");
    ASSERT_TRUE(reached) << log;
    EXPECT_EQ(code, 128 + SIGTERM) << log;
    EXPECT_NE(log.find("jamsweep resume " + a + " " + b + " --threads 2"), std::string::npos)
        << log;
    EXPECT_NE(log.find("12 tasks to run on 2 threads"), std::string::npos) << log;
    EXPECT_TRUE(std::regex_search(log, std::regex("start  linear nu=0.63 .* \\[resume-a\\]")))
        << log;
    const pid_t again = spawnJamsweep({"resume", (dir / "resume-a.sqlite").string(),
                                       (dir / "resume-b.sqlite").string(), "--threads", "2"},
                                      dir / "log.txt");
    ASSERT_EQ(waitExit(again), 0) << slurp(dir / "log.txt");
    test::TaskResults both = test::taskResults(dir / "resume-a.sqlite");
    EXPECT_EQ(both.size(), 6u);
    for (auto& [key, values] : test::taskResults(dir / "resume-b.sqlite"))
        EXPECT_TRUE(both.emplace(key, values).second) << key << " is in both databases";
    expectBitwiseEqual(both, ref);
    for (const char* db : {"resume-a.sqlite", "resume-b.sqlite"})
        EXPECT_EQ(processOutcomes(dir / db), (std::vector<std::string>{"interrupted", "finished"}))
            << db;
}

// A run over several databases takes every lock before it touches any of them: one held by
// another process refuses the whole run, and the free database is not even created.
TEST(Resume, ARunOverSeveralDatabasesIsRefusedWhenOneIsBusy) {
    const fs::path dir = makeCampaign("busy");
    const pid_t first = startLockHolder(dir);
    ASSERT_GT(first, 0) << slurp(dir / "log1.txt");
    std::string other =
        std::regex_replace(slurp(dir / "c.toml"), std::regex("resume-test"), "free");
    std::ofstream(dir / "free.toml") << other;
    const pid_t second = spawnJamsweep(
        {"run", (dir / "free.toml").string(), (dir / "c.toml").string()}, dir / "log2.txt");
    const int code = waitExit(second);
    kill(first, SIGKILL);
    waitExit(first);
    EXPECT_NE(code, 0);
    EXPECT_NE(slurp(dir / "log2.txt").find("another jamsweep process"), std::string::npos)
        << slurp(dir / "log2.txt");
    EXPECT_FALSE(fs::exists(dir / "free.sqlite"));
}
