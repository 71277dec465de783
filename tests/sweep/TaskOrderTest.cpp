#include "sweep/TaskOrder.hpp"

#include <gtest/gtest.h>

#include "engine/Error.hpp"

using namespace jamsweep;

namespace {

std::vector<TaskRow> rows(const std::vector<double>& costs) {
    std::vector<TaskRow> out;
    for (std::size_t i = 0; i < costs.size(); ++i) {
        TaskRow r;
        r.id = static_cast<std::int64_t>(i + 1);
        r.spec.cost = costs[i];
        out.push_back(r);
    }
    return out;
}

std::vector<std::int64_t> ids(const std::vector<TaskRow>& tasks) {
    std::vector<std::int64_t> out;
    for (const TaskRow& t : tasks)
        out.push_back(t.id);
    return out;
}

} // namespace

TEST(TaskOrder, SortsByCostAndKeepsTheListingOrderAmongEqualCosts) {
    // Costs 3, 1, 3, 2, 1 (ids 1..5): the two cost-3 and the two cost-1 tasks keep their order.
    std::vector<TaskRow> t = rows({3, 1, 3, 2, 1});
    orderTasks(t, TaskOrder::LongestFirst);
    EXPECT_EQ(ids(t), (std::vector<std::int64_t>{1, 3, 4, 2, 5}));
    t = rows({3, 1, 3, 2, 1});
    orderTasks(t, TaskOrder::ShortestFirst);
    EXPECT_EQ(ids(t), (std::vector<std::int64_t>{2, 5, 4, 1, 3}));
}

TEST(TaskOrder, StartedTasksGoFirstInEitherOrder) {
    // Ids 2 and 3 have checkpoints: they lead, sorted among themselves, then the rest.
    const auto started = [](const TaskRow& t) { return t.id == 2 || t.id == 3; };
    std::vector<TaskRow> t = rows({3, 1, 3, 2, 1});
    orderTasks(t, TaskOrder::ShortestFirst, started);
    EXPECT_EQ(ids(t), (std::vector<std::int64_t>{2, 3, 5, 4, 1}));
    t = rows({3, 1, 3, 2, 1});
    orderTasks(t, TaskOrder::LongestFirst, started);
    EXPECT_EQ(ids(t), (std::vector<std::int64_t>{3, 2, 1, 4, 5}));
}

TEST(TaskOrder, NamesRoundTripAndAnUnknownNameIsRefusedByName) {
    for (TaskOrder o : {TaskOrder::LongestFirst, TaskOrder::ShortestFirst})
        EXPECT_EQ(parseTaskOrder(taskOrderName(o)), o);
    try {
        parseTaskOrder("Longest-First");
        FAIL() << "accepted a misspelt order";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        EXPECT_NE(std::string(e.what()).find("'Longest-First'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("shortest-first"), std::string::npos) << e.what();
    }
}
