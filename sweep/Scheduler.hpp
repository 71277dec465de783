#pragma once
// Runs the open tasks of one or several databases concurrently with oneTBB, in the order
// SweepOptions::order names (longest expected first by default, so that the sweep does not end on
// one lone long task), over all of them at once: --threads bounds the tasks in flight on the
// machine, whatever the number of campaigns. Workers only compute and write their own run files;
// the calling thread is the single writer of every database and drives the progress display.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"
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

// One database's part of a sweep: its open tasks (each once), where their results go.
struct SweepSource {
    ResultStore* store = nullptr;
    std::vector<TaskRow> tasks;
    std::string label; // named after each task in the progress lines; empty for none
};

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

// The tasks of all sources are ordered together (ties keep the sources' order, then each one's
// own), and run on options.threads workers in all.
SweepReport runSweep(std::vector<SweepSource> sources, const SweepOptions& options);

// Every source's tasks in one list, in the order they start (taskStartOrder over all of them; a
// task counts as started when its run file exists in its source's runs directory), with the
// source of each and its label. The sources' task lists are moved from.
struct MergedTasks {
    std::vector<TaskRow> tasks;
    std::vector<std::size_t> source;
    std::vector<std::string> labels;
};
MergedTasks mergeSources(std::vector<SweepSource>& sources, TaskOrder order,
                         const std::vector<std::filesystem::path>& runs);
SweepReport runSweep(ResultStore& store, std::vector<TaskRow> tasks, const SweepOptions& options);

struct TaskOutcome;
// Records a task's outcome in the database and counts it in the report; the writer of the
// scheduler and rank 0 of the MPI farm share it.
void recordOutcome(ResultStore& store, std::int64_t task_id, const TaskOutcome& outcome,
                   SweepReport& report);

} // namespace jamsweep
