#include "analysis/Gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "engine/Error.hpp"

extern char** environ;

namespace jamsweep::analysis {

namespace {

std::optional<std::filesystem::path> onPath(const std::string& program) {
    if (program.find('/') != std::string::npos) {
        if (::access(program.c_str(), X_OK) == 0) return std::filesystem::path(program);
        return std::nullopt;
    }
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) continue;
        const std::filesystem::path candidate = std::filesystem::path(dir) / program;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return std::nullopt;
}

// How a child ended: its exit status, or -1 with why it could not be run or did not exit.
struct SpawnResult {
    int status = -1;
    std::string problem;
};

// Runs argv (no shell) with stdout and stderr sent to `log`.
SpawnResult spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    std::vector<char*> argv;
    for (const std::string& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    // glibc reports a failed exec or file action (the log not writable) as the returned errno.
    if (rc != 0)
        return {-1, "cannot run " + args[0] + " with its output to " + log.string() + ": " +
                        std::strerror(rc)};
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return {-1, "waiting for " + args[0] + ": " + std::strerror(errno)};
    if (WIFEXITED(status)) return {WEXITSTATUS(status), ""};
    if (WIFSIGNALED(status))
        return {-1, args[0] + " was killed by signal " + std::to_string(WTERMSIG(status))};
    return {-1, args[0] + " did not exit"};
}

// Removes a log this file's spawn wrote: a directory of that name (which made the spawn fail) is
// the user's, not ours.
void removeLog(const std::filesystem::path& log) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(log, ec)) std::filesystem::remove(log, ec);
}

std::string readAll(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace

GnuplotProbe findGnuplot(const std::string& program) {
    GnuplotProbe probe;
    const auto found = onPath(program);
    if (!found) {
        probe.problem = "gnuplot is not installed (" + program +
                        " not found on PATH; apt-get install gnuplot-nox)";
        return probe;
    }
    // The error_code overloads throughout: a filesystem_error would reach the CLI as an internal
    // error; without a temporary directory the probe's log goes to /tmp.
    std::error_code ec;
    std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
    if (ec) tmp = "/tmp";
    const std::filesystem::path log =
        tmp / ("jamsweep-gnuplot-probe-" + std::to_string(::getpid()) + ".log");
    const SpawnResult rc = spawn({found->string(), "-e", "set terminal pngcairo"}, log);
    const std::string out = readAll(log);
    removeLog(log);
    if (!rc.problem.empty()) {
        probe.problem = rc.problem;
        return probe;
    }
    if (rc.status != 0) {
        probe.problem = found->string() + " cannot draw PNG (set terminal pngcairo failed: " +
                        out.substr(0, out.find('\n')) + ")";
        return probe;
    }
    probe.program = *found;
    return probe;
}

void runGnuplot(const std::filesystem::path& program, const std::filesystem::path& script) {
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(script, ec);
    if (ec)
        throw Error(ErrorCode::Storage,
                    script.string() + ": cannot make the path absolute (" + ec.message() + ")");
    const std::filesystem::path log = abs.string() + ".log";
    // gnuplot changes into the script's directory itself, so the script names its files plainly.
    std::string dir;
    for (char c : abs.parent_path().string())
        dir += c == '\'' ? std::string("''") : std::string(1, c); // gnuplot's quoting
    const std::string cd = "cd '" + dir + "'";
    const SpawnResult rc = spawn({program.string(), "-e", cd, abs.string()}, log);
    const std::string out = readAll(log);
    removeLog(log);
    if (!rc.problem.empty())
        throw Error(ErrorCode::RunFailed,
                    "gnuplot failed on " + abs.filename().string() + ": " + rc.problem);
    if (rc.status != 0) {
        // gnuplot's last line is its error (the lines before it echo the offending command).
        std::string last = out;
        while (!last.empty() && (last.back() == '\n' || last.back() == ' '))
            last.pop_back();
        const auto nl = last.rfind('\n');
        if (nl != std::string::npos) last = last.substr(nl + 1);
        if (last.empty()) last = "exit status " + std::to_string(rc.status) + ", and no message";
        throw Error(ErrorCode::RunFailed,
                    "gnuplot failed on " + abs.filename().string() + ": " + last);
    }
}

} // namespace jamsweep::analysis
