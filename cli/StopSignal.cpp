#include "cli/StopSignal.hpp"
#include "cli/SignalSafeUtc.hpp"

#include <csignal>
#include <cstddef>
#include <ctime>
#include <unistd.h>

namespace jamsweep::cli {

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_stamp = 0; // stderr is a log, not a terminal: lines carry the time

void onSignal(int sig) {
    if (g_stop.load()) _exit(128 + sig);
    g_signal = sig;
    g_stop.store(true);
    const char msg[] = "jamsweep: stopping: checkpointing the running tasks (again to quit now)\n";
    char line[sizeof msg + 32];
    std::size_t n = 0;
    if (!g_stamp) line[n++] = '\n'; // after the live line
    if (g_stamp) formatUtcSignalSafe(std::time(nullptr), line + n), n += 21;
    for (std::size_t k = 0; k + 1 < sizeof msg; ++k)
        line[n++] = msg[k];
    [[maybe_unused]] ssize_t w = write(STDERR_FILENO, line, n);
}

} // namespace

const std::atomic<bool>& installStopHandlers() {
    g_stamp = ::isatty(STDERR_FILENO) ? 0 : 1;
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
