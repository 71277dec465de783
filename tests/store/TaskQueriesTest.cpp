// status's questions about a database's tasks, against tasks whose states the test set.
#include <gtest/gtest.h>

#include <filesystem>

#include "StoreTestFiles.hpp"
#include "store/ResultStore.hpp"
#include "store/TaskQueries.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

TaskSpec spec(const std::string& key, double nu, double gamma, double cost) {
    TaskSpec s = test::taskSpec(key, nu, gamma);
    s.config.seed = 7;
    s.config.n = 500;
    s.cost = cost;
    return s;
}

SimulationResult result() {
    SimulationResult r;
    for (auto& e : r.estimates)
        e.mean = 1.0, e.error = 0.1, e.effective_samples = 50, e.converged = true, e.samples = 1000;
    r.strain = 5.0;
    r.steps = 10;
    return r;
}

} // namespace

TEST(TaskQueries, AnswerFromTheTasksStates) {
    const fs::path db = test::freshStoreDir("task-queries") / "c.sqlite";
    ResultStore store = ResultStore::openForWriting(db);
    const auto c1 = store.upsertCampaign("one", "one.toml", "text", "hash");
    const auto c2 = store.upsertCampaign("two", "two.toml", "text2", "hash2");
    const auto done = store.addTask(c1, spec("k-done", 0.63, 1e-2, 1e6));
    const auto once = store.addTask(c1, spec("k-once", 0.64, 1e-3, 2e6));
    const auto twice = store.addTask(c1, spec("k-twice", 0.65, 1e-3, 5e6));
    TaskSpec cp = spec("k-cp", 0.0, 1e-4, 3e6);
    cp.config.ensemble = Ensemble::ConstantPressure;
    cp.config.pi_target = 1.25e-3;
    const auto pressure = store.addTask(c2, cp);
    store.addTask(c2, spec("k-pending", 0.66, 1e-2, 4e6));

    store.markRunning(done, "host", "v");
    store.markDone(done, result(), 1.0);
    store.markRunning(twice, "host", "v");
    store.markFailed(twice, "blew up");
    store.retryFailed(c1, 5);
    store.markRunning(twice, "host", "v");
    store.markFailed(twice, "blew up again");
    store.markRunning(once, "host", "v");
    store.markFailed(once, "blew up once");
    store.markRunning(pressure, "host", "v");
    store.markFailed(pressure, "barostat");

    // Campaign one: two failed, at one and two attempts.
    const RetriableFailures three = retriableFailures(store, c1, 3);
    EXPECT_EQ(three.count, 2);
    EXPECT_DOUBLE_EQ(three.cost, 7e6);
    EXPECT_DOUBLE_EQ(three.largest, 5e6);
    const RetriableFailures two = retriableFailures(store, c1, 2);
    EXPECT_EQ(two.count, 1) << "the task failed twice has used its two attempts";
    EXPECT_DOUBLE_EQ(two.cost, 2e6);
    EXPECT_EQ(retriableFailures(store, c1, 1).count, 0);
    EXPECT_EQ(retriableFailures(store, c2, 3).count, 1);
    EXPECT_DOUBLE_EQ(retriableFailures(store, c2, 3).largest, 3e6);

    const auto failed = failedTasks(store, 10, "Pi");
    ASSERT_EQ(failed.size(), 3u);
    EXPECT_EQ(failed[0].point.label, "nu");
    EXPECT_DOUBLE_EQ(failed[0].point.value, 0.64);
    EXPECT_DOUBLE_EQ(failed[0].point.gamma, 1e-3);
    EXPECT_EQ(failed[0].point.seed, 7);
    EXPECT_EQ(failed[0].point.law, "linear");
    EXPECT_EQ(failed[0].error, "blew up once") << "in the order the tasks were added";
    EXPECT_EQ(failed[1].error, "blew up again") << "the latest error";
    EXPECT_EQ(failed[2].point.label, "Pi") << "a constant-pressure task's target pressure";
    EXPECT_DOUBLE_EQ(failed[2].point.value, 1.25e-3);
    EXPECT_EQ(failedTasks(store, 2, "Pi").size(), 2u);

    const auto run_file = taskOfRunFile(store, "hk-cp.h5", "Pi*");
    ASSERT_TRUE(run_file.has_value());
    EXPECT_EQ(run_file->point.label, "Pi*");
    EXPECT_DOUBLE_EQ(run_file->point.value, 1.25e-3);
    EXPECT_EQ(run_file->key, "k-cp");
    EXPECT_EQ(run_file->n, 500);
    EXPECT_DOUBLE_EQ(run_file->cost, 3e6);
    EXPECT_EQ(taskOfRunFile(store, "hk-done.h5", "Pi*")->point.label, "nu");
    EXPECT_FALSE(taskOfRunFile(store, "nosuch.h5", "Pi*").has_value());

    EXPECT_EQ(doneTaskCount(store), 1);
    EXPECT_EQ(doneTaskKeys(store), std::set<std::string>{"k-done"});
}
