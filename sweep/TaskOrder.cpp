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

std::vector<std::size_t> taskStartOrder(const std::vector<TaskRow>& tasks, TaskOrder order,
                                        const std::function<bool(std::size_t)>& started) {
    std::vector<std::size_t> index(tasks.size());
    std::vector<char> resumed(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
        index[i] = i;
        resumed[i] = started && started(i) ? 1 : 0;
    }
    const bool longest = order == TaskOrder::LongestFirst;
    std::stable_sort(index.begin(), index.end(), [&](std::size_t a, std::size_t b) {
        if (resumed[a] != resumed[b]) return resumed[a] > resumed[b];
        return longest ? tasks[a].spec.cost > tasks[b].spec.cost
                       : tasks[a].spec.cost < tasks[b].spec.cost;
    });
    return index;
}

void orderTasks(std::vector<TaskRow>& tasks, TaskOrder order,
                const std::function<bool(const TaskRow&)>& started) {
    const std::vector<std::size_t> index =
        taskStartOrder(tasks, order, [&](std::size_t i) { return started && started(tasks[i]); });
    std::vector<TaskRow> sorted;
    sorted.reserve(tasks.size());
    for (std::size_t i : index)
        sorted.push_back(std::move(tasks[i]));
    tasks = std::move(sorted);
}

} // namespace jamsweep
