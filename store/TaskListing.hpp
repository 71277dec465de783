#pragma once
// Every task the databases hold, finished or not, as a planner of new runs needs them: which
// seeds a state point has used, and which of its tasks are still to bring a run. Reading never
// changes a database.
#include <filesystem>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct ListedTask {
    std::string hash; // the task's identity: the same task in two databases is one task
    std::string law;
    std::int64_t n = 0;
    double eta = 0.0, dt = 0.0;
    bool constant_pressure = false;
    double nu = 0.0, gamma = 0.0; // nu: the volume fraction asked for (constant volume)
    std::int64_t seed = 0;
    TaskStatus status = TaskStatus::Pending;
    // Linked to a campaign: a pending task outside every campaign (one an edited campaign file
    // dropped) is run by no `run` or `resume`.
    bool in_campaign = true;
};

// Every task of the databases (each opened read-only and read once), in campaigns or not. A task
// found in several is listed once, as done if any copy is done, else running if any copy runs,
// and in a campaign if any copy is (a stale 'running' copy outside every campaign does not hide
// a pending one that a campaign will run).
std::vector<ListedTask> listTasks(const std::vector<std::filesystem::path>& databases);

} // namespace jamsweep
