// Which reruns fill-correlations --rerun picks: the Gamma floor, cheapest first, and the budget.
#include <gtest/gtest.h>

#include "engine/Error.hpp"
#include "sweep/CorrelationRerun.hpp"

using namespace jamsweep;

namespace {

RerunCandidate candidate(std::int64_t task, double gamma, double cost) {
    RerunCandidate c;
    c.task = task;
    c.spec.config.shear_rate = gamma;
    c.spec.cost = cost;
    return c;
}

std::vector<std::int64_t> tasks(const std::vector<RerunCandidate>& v) {
    std::vector<std::int64_t> out;
    for (const RerunCandidate& c : v)
        out.push_back(c.task);
    return out;
}

} // namespace

TEST(CorrelationRerun, SelectsAboveTheGammaFloorCheapestFirstWithinTheBudget) {
    const std::vector<RerunCandidate> all = {candidate(1, 1e-4, 40.0), candidate(2, 1e-3, 4.0),
                                             candidate(3, 1e-2, 0.4), candidate(4, 1e-5, 400.0),
                                             candidate(5, 1e-3, 4.0)};
    EXPECT_EQ(tasks(selectReruns(all, 0.0, 0.0)), (std::vector<std::int64_t>{3, 2, 5, 1, 4}))
        << "no limit: all, cheapest first, ties in their order";
    EXPECT_EQ(tasks(selectReruns(all, 1e-3, 0.0)), (std::vector<std::int64_t>{3, 2, 5}));
    // 8.4 fits 3, 2 and 5 exactly; 40 does not fit what is left, nor anything after it.
    EXPECT_EQ(tasks(selectReruns(all, 0.0, 8.4)), (std::vector<std::int64_t>{3, 2, 5}));
    // 41: 3 and 2 (4.4), then 5 (8.4); 1 (40) does not fit the 32.6 left.
    EXPECT_EQ(tasks(selectReruns(all, 0.0, 41.0)), (std::vector<std::int64_t>{3, 2, 5}));
    EXPECT_EQ(tasks(selectReruns(all, 0.0, 48.4)), (std::vector<std::int64_t>{3, 2, 5, 1}));
    EXPECT_TRUE(selectReruns(all, 0.1, 0.0).empty());
    EXPECT_TRUE(selectReruns(all, 0.0, 0.3).empty());
}

TEST(CorrelationRerun, ThreadsBelowOneAreRefused) {
    EXPECT_THROW(rerunTasks({}, "/nonexistent", 0, TaskRunOptions{}, nullptr), Error);
}
