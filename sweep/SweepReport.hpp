#pragma once
// What a sweep did (counts, wall, busy and CPU time), and the one place an outcome is recorded
// in the database and counted: the threaded scheduler's writer and rank 0 of the MPI farm share it.
#include <cstdint>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct SweepReport {
    int done = 0, failed = 0, interrupted = 0, resumed = 0;
    int lost_workers = 0; // MPI ranks that stopped answering: their tasks are pending again
    int threads = 1;
    double wall_s = 0.0;
    double busy_s = 0.0; // summed task time: busy core-seconds
    double cpu_s = 0.0;  // CPU time the tasks' threads got: below busy_s when cores are shared
    double efficiency() const { return wall_s > 0.0 ? busy_s / (threads * wall_s) : 0.0; }
    // The share of a core a busy task thread got: 1 on free cores, less when oversubscribed.
    double cpuShare() const { return busy_s > 0.0 ? cpu_s / busy_s : 0.0; }
};

struct TaskOutcome;
// Records a task's outcome in the database and counts it in the report.
void recordOutcome(ResultStore& store, std::int64_t task_id, const TaskOutcome& outcome,
                   SweepReport& report);

} // namespace jamsweep
