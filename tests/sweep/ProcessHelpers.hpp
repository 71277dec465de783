#pragma once
// For the end-to-end tests of the sweep: start the real binary (directly or under mpirun), wait
// for it, and read back every result of a database for a bitwise comparison.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "store/ResultStore.hpp"

extern char** environ;

namespace jamsweep::test {

// Starts argv[0] (a path) with stdout and stderr appended to log.
inline pid_t spawnProcess(std::vector<std::string> args, const std::filesystem::path& log) {
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

inline int waitExit(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return -1;
}

// waitExit for a job that ends by MPI_Abort or a dead rank: Open MPI 4.1's mpirun has been seen
// to hang there after every rank had exited (ORTE_ERROR_LOG "Data unpack would read past end of
// buffer" in show_help.c, then never reaping them; once in many runs, under load). After
// `seconds` the job is killed and its exit reported as 128 + SIGKILL, with a line in `log`:
// the test then checks what the ranks left, as after any failed job.
inline int waitExitWithin(pid_t pid, double seconds, const std::filesystem::path& log) {
    for (double waited = 0.0; waited < seconds; waited += 0.05) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
            if (WIFEXITED(status)) return WEXITSTATUS(status);
            if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
            return -1;
        }
        usleep(50000);
    }
    kill(pid, SIGKILL);
    std::ofstream(log, std::ios::app)
        << "test: mpirun had not exited after " << seconds << " s; killed\n";
    return waitExit(pid);
}

// A new empty directory <tmp>/jamsweep-<prefix>-<name>-<pid> holding c.toml with the given text.
inline std::filesystem::path campaignDir(const std::string& prefix, const std::string& name,
                                         const char* text) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() /
        ("jamsweep-" + prefix + "-" + name + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "c.toml") << text;
    return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// The run files (*.h5, so not a half-written temporary) in a campaign's runs directory. A task's
// run file appears at its first checkpoint.
inline int countRunFiles(const std::filesystem::path& runs) {
    std::error_code ec;
    int n = 0;
    for (std::filesystem::directory_iterator it(runs, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().extension() == ".h5") ++n;
    return n;
}

// Waits until the runs directory holds at least `count` run files, polling every 5 ms, for at most
// `timeout`. The fault tests signal on this event rather than after a fixed delay, so that a
// fast machine cannot finish the campaign before the signal and a slow one cannot be hit before
// its first checkpoint.
inline bool waitForRunFiles(const std::filesystem::path& runs, int count,
                            std::chrono::seconds timeout = std::chrono::seconds(120)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (countRunFiles(runs) >= count) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

using TaskResults = std::map<std::string, std::vector<double>>;

// Every numeric result column of every task, keyed by task key; the clocks and the row id (local
// to its database) are left out. Checks
// the database's integrity and that no task is listed twice.
inline TaskResults taskResults(const std::filesystem::path& db) {
    ResultStore store = ResultStore::openForReading(db);
    auto check = store.database().prepare("PRAGMA integrity_check");
    EXPECT_TRUE(check.step());
    EXPECT_EQ(check.getText(0), "ok");
    auto st = store.database().prepare(
        "SELECT t.key, r.* FROM task_results r JOIN tasks t ON t.id = r.task_id");
    TaskResults out;
    while (st.step()) {
        std::vector<double> v;
        for (int i = 1; i < st.columnCount(); ++i) {
            const std::string name = st.columnName(i);
            if (name == "recorded_at" || name == "particle_steps_per_s") continue; // clocks
            if (name == "task_id") continue;
            v.push_back(st.getDouble(i));
        }
        EXPECT_TRUE(out.emplace(st.getText(0), v).second) << "duplicated row " << st.getText(0);
    }
    return out;
}

inline void expectBitwiseEqual(const TaskResults& a, const TaskResults& b, std::size_t tasks) {
    ASSERT_EQ(a.size(), tasks);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [key, va] : a) {
        ASSERT_TRUE(b.count(key)) << key;
        const auto& vb = b.at(key);
        ASSERT_EQ(va.size(), vb.size());
        EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0) << key;
    }
}

} // namespace jamsweep::test
