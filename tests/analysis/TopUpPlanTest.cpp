// Planning more runs for the state points above a target relative error: how many, with which
// seeds, and what is refused.
#include "analysis/TopUpPlan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/Error.hpp"

using namespace jamsweep;
using namespace jamsweep::analysis;

namespace {

// A finished run with relative errors rel of Sigma and of Pi.
ResultRecord run(double nu, double gamma, double rel, std::int64_t seed,
                 const std::string& law = "linear", double production = 10.0) {
    ResultRecord r;
    r.campaign = "c";
    r.law = law;
    r.task_hash = law + std::to_string(nu) + "/" + std::to_string(gamma) + "/" +
                  std::to_string(seed) + "/" + std::to_string(production);
    r.n = 1728;
    r.eta = 1.0;
    r.dt = 0.05;
    r.nu = nu;
    r.gamma = gamma;
    r.seed = seed;
    r.sigma = {1e-3, rel * 1e-3};
    r.pi = {2e-3, rel * 2e-3};
    r.strain = production;
    r.equilibrate_strain = 2.0;
    r.production_strain = production;
    return r;
}

ListedTask queued(double nu, double gamma, std::int64_t seed, TaskStatus status,
                  const std::string& law = "linear") {
    ListedTask t;
    t.hash =
        "q" + law + std::to_string(nu) + "/" + std::to_string(gamma) + "/" + std::to_string(seed);
    t.law = law, t.n = 1728, t.eta = 1.0, t.dt = 0.05;
    t.nu = nu, t.gamma = gamma, t.seed = seed, t.status = status;
    return t;
}

} // namespace

TEST(TopUpPlan, CountsRunsFromTheInverseSquareLawAndTakesTheSmallestFreeSeeds) {
    // nu 0.63: one run at 6%: 3% needs (6/3)^2 = 4 runs, so seeds 2, 3, 4. nu 0.62 is at 2%:
    // within the target, not planned.
    const TopUpPlan plan = planTopUp({run(0.63, 1e-4, 0.06, 1), run(0.62, 1e-4, 0.02, 1)}, {}, {});
    EXPECT_EQ(plan.points_checked, 2u);
    ASSERT_EQ(plan.points.size(), 1u);
    const TopUpPoint& p = plan.points[0];
    EXPECT_DOUBLE_EQ(p.nu, 0.63);
    EXPECT_EQ(p.runs, 1);
    EXPECT_EQ(p.runs_needed, 4);
    EXPECT_EQ(p.new_seeds, (std::vector<std::uint64_t>{2, 3, 4}));
    EXPECT_FALSE(p.capped());
    EXPECT_DOUBLE_EQ(plan.equilibrate_strain, 2.0);
    EXPECT_DOUBLE_EQ(plan.production_strain, 10.0);
    // Three runs of N (2 + 10) / (Gamma dt) particle-steps.
    EXPECT_DOUBLE_EQ(plan.cost, 3 * 1728 * 12.0 / (1e-4 * 0.05));
    // In whole steps, as a task's own cost: at Gamma = 3e-4 the strains 2 and 10 take
    // ceil(133333.3) + ceil(666666.7) = 800001 steps, not 800000.
    const TopUpPlan odd = planTopUp({run(0.63, 3e-4, 0.06, 1)}, {}, {});
    EXPECT_DOUBLE_EQ(odd.cost, 3 * 1728 * 800001.0);
    // A safety factor of 1.5 on the errors: (9/3)^2 = 9 runs in all.
    TopUpOptions o;
    o.safety = 1.5;
    EXPECT_EQ(planTopUp({run(0.63, 1e-4, 0.06, 1)}, {}, o).points[0].runs_needed, 9);
}

TEST(TopUpPlan, QueuedTasksCountAndNoSeedIsUsedTwice) {
    // Seed 1 done, seed 2 pending, seed 3 failed (its seed is taken, but it brings no run),
    // seed 5 running: 4 runs needed, 1 done + 2 queued, so one new run, with seed 4.
    const std::vector<ListedTask> open = {
        queued(0.63, 1e-4, 2, TaskStatus::Pending), queued(0.63, 1e-4, 3, TaskStatus::Failed),
        queued(0.63, 1e-4, 5, TaskStatus::Running), queued(0.64, 1e-4, 4, TaskStatus::Pending)};
    TopUpPlan plan = planTopUp({run(0.63, 1e-4, 0.06, 1)}, open, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].queued, 2);
    EXPECT_EQ(plan.points[0].new_seeds, (std::vector<std::uint64_t>{4}));
    EXPECT_EQ(plan.pointsWithNewRuns(), 1u);
    // Planning again once the file's task is queued plans nothing new: topup is idempotent.
    std::vector<ListedTask> later = open;
    later.push_back(queued(0.63, 1e-4, 4, TaskStatus::Pending));
    plan = planTopUp({run(0.63, 1e-4, 0.06, 1)}, later, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_TRUE(plan.points[0].new_seeds.empty());
    EXPECT_EQ(plan.pointsWithNewRuns(), 0u);
    EXPECT_EQ(plan.cost, 0.0);
}

// A pending task that no campaign holds any more (an edited file dropped it) is run by nobody: it
// is not a run to come (its seed stays taken). And a result read twice (a copy of a database
// given with it) is one run, not two.
TEST(TopUpPlan, TasksOutsideEveryCampaignAndCopiesOfAResultDoNotCount) {
    ListedTask dropped = queued(0.63, 1e-4, 2, TaskStatus::Pending);
    dropped.in_campaign = false;
    TopUpPlan plan = planTopUp({run(0.63, 1e-4, 0.06, 1)}, {dropped}, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].queued, 0);
    EXPECT_EQ(plan.points[0].new_seeds, (std::vector<std::uint64_t>{3, 4, 5}));
    const ResultRecord one = run(0.63, 1e-4, 0.06, 1);
    ASSERT_FALSE(one.task_hash.empty());
    plan = planTopUp({one, one}, {}, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].runs, 1);
    EXPECT_EQ(plan.points[0].new_seeds, (std::vector<std::uint64_t>{2, 3, 4}));
}

TEST(TopUpPlan, TheCapLimitsNewRunsAndSaysSo) {
    // 12% needs 16 runs; at most 3 new ones.
    TopUpOptions o;
    o.max_new_runs = 3;
    const TopUpPlan plan = planTopUp({run(0.635, 1e-5, 0.12, 1)}, {}, o);
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].runs_needed, 16);
    EXPECT_EQ(plan.points[0].new_seeds.size(), 3u);
    EXPECT_TRUE(plan.points[0].capped());
}

TEST(TopUpPlan, APointWithoutAnErrorGetsOneRunMore) {
    ResultRecord r = run(0.63, 1e-4, 0.01, 1);
    r.sigma.error = NAN;
    const TopUpPlan plan = planTopUp({r}, {}, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].new_seeds, (std::vector<std::uint64_t>{2}));
}

TEST(TopUpPlan, RefusesAmbiguousModelsMixedProtocolsAndBadOptions) {
    const std::vector<ResultRecord> two_laws = {run(0.63, 1e-4, 0.06, 1),
                                                run(0.63, 1e-4, 0.06, 1, "hertz")};
    try {
        planTopUp(two_laws, {}, {});
        FAIL() << "planned over two models";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        EXPECT_NE(std::string(e.what()).find("hertz, N = 1728"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--law"), std::string::npos) << e.what();
    }
    TopUpOptions hertz;
    hertz.law = "hertz";
    EXPECT_EQ(planTopUp(two_laws, {}, hertz).model.law, "hertz");
    // Two N of one law: --law cannot choose, so it is not offered.
    ResultRecord small = run(0.63, 1e-4, 0.06, 1);
    small.n = 500, small.task_hash += "-500";
    try {
        planTopUp({run(0.63, 1e-4, 0.06, 1), small}, {}, {});
        FAIL() << "planned over two models";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find("--law"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("give only the databases of one"), std::string::npos)
            << e.what();
    }
    // Runs of one point with production strains 10 and 20: a new run cannot repeat both.
    try {
        planTopUp({run(0.63, 1e-4, 0.06, 1), run(0.63, 1e-4, 0.06, 2, "linear", 20.0)}, {}, {});
        FAIL() << "planned over two protocols";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("2 + 10, 2 + 20"), std::string::npos) << e.what();
    }
    using Edit = void (*)(TopUpOptions&);
    for (Edit bad : {Edit([](TopUpOptions& o) { o.target = 0.0; }),
                     Edit([](TopUpOptions& o) { o.target = 1.0; }),
                     Edit([](TopUpOptions& o) { o.safety = 0.9; }),
                     Edit([](TopUpOptions& o) { o.max_new_runs = 0; })}) {
        TopUpOptions o;
        bad(o);
        EXPECT_THROW(planTopUp({run(0.63, 1e-4, 0.06, 1)}, {}, o), Error);
    }
    EXPECT_THROW(planTopUp({}, {}, {}), Error);
}

TEST(TopUpPlan, TheSafetyFactorAlsoChoosesThePoints) {
    // 2.8% is within 3%, but not once multiplied by 1.5 (4.2%): then (4.2/3)^2 = 1.96, 2 runs.
    const std::vector<ResultRecord> r = {run(0.63, 1e-4, 0.028, 1)};
    EXPECT_TRUE(planTopUp(r, {}, {}).points.empty());
    TopUpOptions o;
    o.safety = 1.5;
    const TopUpPlan plan = planTopUp(r, {}, o);
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].runs_needed, 2);
}

TEST(TopUpPlan, ASeedScatterIsPlannedOnOverC4NotTimesTheSafetyFactor) {
    // Three seeds with Sigma 0.9, 1.0, 1.1 e-3 (2% each) and Pi alike at 2e-3 (1%): Sigma's
    // scatter is 5.77% of the mean, its combined own error 1.15%. The safety factor is for
    // blocking errors; a scatter is divided by c4(3) = 0.886 instead: 6.51%, so
    // ceil(3 (6.51/3)^2) = 15 runs, whatever the safety factor (not 12 from the bare scatter,
    // nor 18 from 5.77% x 1.25).
    std::vector<ResultRecord> seeds;
    for (int k = 0; k < 3; ++k) {
        ResultRecord r = run(0.635, 1e-5, 0.01, k + 1);
        r.sigma = {(0.9 + 0.1 * k) * 1e-3, 0.02 * (0.9 + 0.1 * k) * 1e-3};
        seeds.push_back(r);
    }
    for (double safety : {1.0, 1.25}) {
        TopUpOptions o;
        o.safety = safety;
        const TopUpPlan plan = planTopUp(seeds, {}, o);
        ASSERT_EQ(plan.points.size(), 1u) << safety;
        EXPECT_TRUE(plan.points[0].planned_on_scatter);
        EXPECT_NEAR(plan.points[0].planned_rel, 0.1 / std::sqrt(3.0) / (std::sqrt(M_PI) / 2.0),
                    1e-12);
        EXPECT_EQ(plan.points[0].runs_needed, 15) << safety;
        EXPECT_NEAR(plan.points[0].sigma_rel, 0.1 / std::sqrt(3.0), 1e-12); // as reported
    }
    // Three equal seeds at 4%: no scatter; their combined 2.31% times 1.5 is 3.46%, planned on:
    // 3 (3.46/3)^2 = 4 runs.
    std::vector<ResultRecord> equal;
    for (int k = 0; k < 3; ++k)
        equal.push_back(run(0.63, 1e-4, 0.04, k + 1));
    TopUpOptions o;
    o.safety = 1.5;
    const TopUpPlan plan = planTopUp(equal, {}, o);
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_FALSE(plan.points[0].planned_on_scatter);
    EXPECT_EQ(plan.points[0].runs_needed, 4);
    // Two seeds: c4(2) = sqrt(2/pi) = 0.798. Sigma 0.95 and 1.05 e-3 at 1%: scatter 5% over
    // 0.798 = 6.27%, so ceil(2 (6.27/3)^2) = 9.
    std::vector<ResultRecord> two = {run(0.64, 1e-5, 0.01, 1), run(0.64, 1e-5, 0.01, 2)};
    two[0].sigma = {0.95e-3, 0.0095e-3};
    two[1].sigma = {1.05e-3, 0.0105e-3};
    EXPECT_EQ(planTopUp(two, {}, {}).points.at(0).runs_needed, 9);
}

TEST(TopUpPlan, SeedsOfEveryTaskAtThePointAreTakenButOnlyItsOwnModelCounts) {
    // Seed 2 is done in another campaign (not among the records, as with --campaign), seed 3 is
    // a constant-pressure task and seed 4 a Hertz task at the same nu and Gamma: only seed 2 is
    // taken, and none of them is a run to come.
    ListedTask cp = queued(0.63, 1e-4, 3, TaskStatus::Pending);
    cp.constant_pressure = true;
    const std::vector<ListedTask> tasks = {queued(0.63, 1e-4, 2, TaskStatus::Done), cp,
                                           queued(0.63, 1e-4, 4, TaskStatus::Pending, "hertz")};
    const TopUpPlan plan = planTopUp({run(0.63, 1e-4, 0.06, 1)}, tasks, {});
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].queued, 0);
    EXPECT_EQ(plan.points[0].new_seeds, (std::vector<std::uint64_t>{3, 4, 5}));
}

TEST(TopUpPlan, AMissingErrorDoesNotHideTheOtherAndHugeRatiosAreClamped) {
    // No Sigma error, Pi at 12%: the 12% counts, (12/3)^2 = 16 runs.
    ResultRecord r = run(0.63, 1e-4, 0.12, 1);
    r.sigma.error = NAN;
    TopUpOptions o;
    o.max_new_runs = 100;
    EXPECT_EQ(planTopUp({r}, {}, o).points[0].runs_needed, 16);
    // A mean of almost zero: a ratio of 1e12 is clamped, not cast out of range.
    ResultRecord z = run(0.63, 1e-4, 0.01, 1);
    z.sigma.value = 1e-300;
    const TopUpPlan plan = planTopUp({z}, {}, o);
    ASSERT_EQ(plan.points.size(), 1u);
    EXPECT_EQ(plan.points[0].runs_needed, 1000000);
    EXPECT_EQ(plan.points[0].new_seeds.size(), 100u);
}
