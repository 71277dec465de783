#include "cli/StopSignal.hpp"
#include "cli/SignalSafeUtc.hpp"

#include <cerrno>
#include <csignal>
#include <cstddef>
#include <ctime>
#include <unistd.h>

namespace jamsweep::cli {

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_stamp = 0;    // stderr is a log, not a terminal: lines carry the time
volatile std::sig_atomic_t g_live_out = 0; // stdout is a terminal: the live line may be on it

void onSignal(int sig) {
    if (g_stop.load()) _exit(128 + sig);
    const int saved_errno = errno; // write may set it under the interrupted code
    g_signal = sig;
    g_stop.store(true);
    const char msg[] = "jamsweep: stopping: checkpointing the running tasks (again to quit now)\n";
    char line[sizeof msg + 32];
    std::size_t n = 0;
    if (g_live_out) line[n++] = '\n'; // off the live line
    if (g_stamp) formatUtcSignalSafe(std::time(nullptr), line + n), n += 21;
    for (std::size_t k = 0; k + 1 < sizeof msg; ++k)
        line[n++] = msg[k];
    [[maybe_unused]] ssize_t w = write(STDERR_FILENO, line, n);
    errno = saved_errno;
}

} // namespace

const std::atomic<bool>& installStopHandlers() {
    g_stamp = ::isatty(STDERR_FILENO) ? 0 : 1;
    g_live_out = ::isatty(STDOUT_FILENO) ? 1 : 0;
    // A log read through a pipe (`| tee log`): a Ctrl-C ends the reader too, and the next line
    // written would kill the run by SIGPIPE before it checkpoints. Ignored, the write fails and
    // the run stops as asked.
    std::signal(SIGPIPE, SIG_IGN);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return g_stop;
}

int stopSignal() {
    return g_signal;
}

} // namespace jamsweep::cli
