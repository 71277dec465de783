#pragma once
// The order in which a sweep starts its open tasks. Longest first ends a sweep that runs through
// without a long task left alone on one core. Shortest first delivers every cheap state point
// before the costly ones, so a campaign that spans several sessions has a complete coarse grid
// (and fits over its cheap end) early; the ladder's longest tasks then run last.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

enum class TaskOrder { LongestFirst, ShortestFirst };

// "longest-first" or "shortest-first"; anything else throws Error(InvalidInput) naming both.
TaskOrder parseTaskOrder(std::string_view name);
std::string taskOrderName(TaskOrder order);

// Sorts by expected cost (TaskSpec::cost, in particle-steps), keeping the campaign's listing
// order among tasks of equal cost. Tasks for which `started` says true (they have a checkpoint to
// resume from) go before all others, in the same order among themselves: work a stopped process
// left half done is finished first, whatever its size, so that its result comes soonest and its
// run file does not wait behind a whole ladder of new tasks.
void orderTasks(std::vector<TaskRow>& tasks, TaskOrder order,
                const std::function<bool(const TaskRow&)>& started = {});
// The same order as a permutation: element k is the index in `tasks` of the k-th task to start.
std::vector<std::size_t> taskStartOrder(const std::vector<TaskRow>& tasks, TaskOrder order,
                                        const std::function<bool(std::size_t)>& started = {});

} // namespace jamsweep
