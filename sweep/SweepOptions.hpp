#pragma once
// How a sweep runs, on threads (sweep/Scheduler) or as rank 0 of the MPI farm: its task slots,
// order, checkpoint interval, provenance, stop flag, progress display and callbacks.
#include <atomic>
#include <functional>
#include <string>

#include "sweep/Progress.hpp"
#include "sweep/TaskOrder.hpp"

namespace jamsweep {

struct SweepOptions {
    int threads = 0; // 0: all hardware threads
    TaskOrder order = TaskOrder::LongestFirst;
    double checkpoint_interval_s = 60.0;
    std::string host = "unknown", code_version = "unknown";
    const std::atomic<bool>* stop = nullptr; // set from the CLI's signal handler
    Progress* progress = nullptr;
    // Called from the writer's loop while tasks run (ProcessRecord::beat, which limits its own
    // rate): a process killed mid-sweep is then known to have run until its last beat.
    std::function<void()> heartbeat;
    // Called once the sweep knows its task slots, before the first task: under MPI only after
    // the workers' hellos (so the processes table can record the job's slots, not 0).
    std::function<void(int)> slots_known;
};

} // namespace jamsweep
