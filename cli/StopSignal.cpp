#include "cli/StopSignal.hpp"

#include <csignal>
#include <unistd.h>

namespace jamsweep::cli {

namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

void onSignal(int sig) {
    if (g_stop.load()) _exit(128 + sig);
    g_signal = sig;
    g_stop.store(true);
    const char msg[] =
        "\njamsweep: stopping: checkpointing the running tasks (again to quit now)\n";
    [[maybe_unused]] ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
}

} // namespace

const std::atomic<bool>& installStopHandlers() {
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
