#pragma once
// The MPI backend (docs/cluster.md). Rank 0 is the only process that opens the database: it hands
// tasks out, longest first, to the free slots of ranks 1..K-1 and records every state change. A
// worker runs up to its slot count of tasks at once with TBB (sweep/TaskRunner: it writes only the
// task's run file) and reports each outcome by message. Built only with JAMSWEEP_MPI; an
// MpiSession must live while these run.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"
#include "sweep/Scheduler.hpp"

namespace jamsweep {

struct LostWorker {
    int rank = 0;
    std::string host;
    int tasks = 0; // tasks it held, set back to pending
};

struct FarmOptions {
    int threads = 0; // task slots per worker; 0: the CPUs the worker may run on (its affinity)
    double heartbeat_interval_s = 5.0; // a worker's; also carries its tasks' progress
    // Rank 0 gives up on a worker it has not heard from for this long: its tasks go back to
    // pending, and nothing more is given to it in this run.
    double heartbeat_timeout_s = 120.0;
    std::string host = "unknown", code_version = "unknown"; // of this rank
    const std::atomic<bool>* stop = nullptr; // a worker's signal flag (rank 0: SweepOptions::stop)
    // Rank 0: told when it gives up on a worker, with the seconds of silence.
    std::function<void(const LostWorker&, double)> on_lost;
};

// Rank 0. Its destructor tells every worker to shut down (they checkpoint what still runs), so a
// coordinator that is unwound by an error does not leave the workers waiting.
class FarmCoordinator {
public:
    FarmCoordinator(int ranks, const FarmOptions& options);
    ~FarmCoordinator();
    FarmCoordinator(const FarmCoordinator&) = delete;
    FarmCoordinator& operator=(const FarmCoordinator&) = delete;

    // Runs the tasks on the workers and records them in the store, like runSweep (of the sweep
    // options it uses the checkpoint interval, stop and progress); the report's threads are the
    // worker slots. Returns when every task is recorded, given back or lost.
    SweepReport run(ResultStore& store, std::vector<TaskRow> tasks, const SweepOptions& options);
    // The same over several databases, their tasks in one start order (ties in the order of the
    // sources), each task's outcome recorded in its own database.
    SweepReport run(std::vector<SweepSource> sources, const SweepOptions& options);
    // Tells the workers to end. Idempotent.
    void shutdown();
    const std::vector<LostWorker>& lostWorkers() const noexcept;

private:
    struct State; // the workers, lost ranks and wire ids, over every run
    class Run;    // one run's tasks and their holders
    std::unique_ptr<State> m_state;
};

// Ranks 1..K-1: runs what rank 0 assigns until it shuts the farm down. Returns the number of
// tasks this worker ran.
int serveFarm(const FarmOptions& options);

} // namespace jamsweep
