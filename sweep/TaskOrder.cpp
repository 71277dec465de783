#include "sweep/TaskOrder.hpp"

#include <algorithm>

#include "engine/Error.hpp"

namespace jamsweep {

TaskOrder parseTaskOrder(std::string_view name) {
    if (name == "longest-first") return TaskOrder::LongestFirst;
    if (name == "shortest-first") return TaskOrder::ShortestFirst;
    throwInvalid("task order '" + std::string(name) +
                 "' is not one of longest-first, shortest-first");
}

std::string taskOrderName(TaskOrder order) {
    return order == TaskOrder::LongestFirst ? "longest-first" : "shortest-first";
}

void orderTasks(std::vector<TaskRow>& tasks, TaskOrder order,
                const std::function<bool(const TaskRow&)>& started) {
    std::vector<std::pair<bool, TaskRow>> keyed;
    keyed.reserve(tasks.size());
    for (TaskRow& t : tasks)
        keyed.emplace_back(started && started(t), std::move(t));
    const bool longest = order == TaskOrder::LongestFirst;
    std::stable_sort(keyed.begin(), keyed.end(), [longest](const auto& a, const auto& b) {
        if (a.first != b.first) return a.first;
        return longest ? a.second.spec.cost > b.second.spec.cost
                       : a.second.spec.cost < b.second.spec.cost;
    });
    for (std::size_t i = 0; i < tasks.size(); ++i)
        tasks[i] = std::move(keyed[i].second);
}

} // namespace jamsweep
