#pragma once
// Runs the open tasks of one or several databases concurrently with oneTBB, in the order
// SweepOptions::order names (longest expected first by default, so that the sweep does not end on
// one lone long task), over all of them at once: --threads bounds the tasks in flight on the
// machine, whatever the number of campaigns. Workers only compute and write their own run files;
// the calling thread is the single writer of every database and drives the progress display.
#include <filesystem>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"
#include "sweep/SweepOptions.hpp"
#include "sweep/SweepReport.hpp"
#include "sweep/TaskOrder.hpp"

namespace jamsweep {

// One database's part of a sweep: its open tasks (each once), where their results go.
struct SweepSource {
    ResultStore* store = nullptr;
    std::vector<TaskRow> tasks;
    std::string label; // named after each task in the progress lines; empty for none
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

} // namespace jamsweep
