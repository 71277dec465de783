#pragma once
// SIGINT and SIGTERM ask running tasks to checkpoint and stop. The flag is the one piece of
// process-wide state, as a signal handler needs; the library only sees a pointer to it. A second
// signal ends the process at once, which is safe: run files are replaced atomically and every
// database change is a transaction.
#include <atomic>

namespace jamsweep::cli {

const std::atomic<bool>& installStopHandlers();
int stopSignal(); // the signal received, 0 if none

} // namespace jamsweep::cli
