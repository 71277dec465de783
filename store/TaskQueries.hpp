#pragma once
// Read-only questions about one database's tasks that `jamsweep status` asks: failed tasks a run
// would retry, the task behind a run file, the latest failures, which tasks are done. The SQL on
// the schema stays in store/.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

// A task's state point as status prints it: "nu" and the volume fraction, or for a
// constant-pressure task its target pressure under the label the caller gives (a v1 database has
// constant-volume tasks only).
struct TaskPoint {
    std::string law;
    std::string label; // "nu", or the caller's label for a target pressure
    double value = 0.0;
    double gamma = 0.0;
    std::int64_t seed = 0;
};

struct RetriableFailures {
    std::int64_t count = 0;
    double cost = 0.0, largest = 0.0; // expected particle-steps: their sum and the largest
};

// The campaign's failed tasks that have failed fewer than max_attempts times.
RetriableFailures retriableFailures(ResultStore& store, std::int64_t campaign_id, int max_attempts);

struct RunFileTask {
    TaskPoint point;
    std::string key;
    std::int64_t n = 0;
    double cost = 0.0;
};

// The task whose run file (relative to the runs directory) this is; none if no task has it.
std::optional<RunFileTask> taskOfRunFile(ResultStore& store, const std::string& run_file,
                                         const std::string& pi_label);

struct FailedTask {
    TaskPoint point;
    std::string error;
};

// The first `limit` failed tasks with an error, in the order they were added.
std::vector<FailedTask> failedTasks(ResultStore& store, int limit, const std::string& pi_label);

std::int64_t doneTaskCount(ResultStore& store);
// The keys of every done task, of any campaign.
std::set<std::string> doneTaskKeys(ResultStore& store);

} // namespace jamsweep
