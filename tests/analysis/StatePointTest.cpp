// Combining repeated runs of a state point, and grouping by model.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/StatePoint.hpp"

using namespace jamsweep;
using namespace jamsweep::analysis;

namespace {

ResultRecord record(double nu, double gamma, double sigma, double err, std::int64_t seed,
                    const std::string& law = "linear") {
    ResultRecord r;
    r.campaign = "c";
    r.law = law;
    r.n = 1728;
    r.eta = 1.0;
    r.dt = 0.05;
    r.nu = nu;
    r.gamma = gamma;
    r.seed = seed;
    r.sigma = {sigma, err};
    r.pi = {2 * sigma, 2 * err};
    r.strain = 10;
    return r;
}

} // namespace

TEST(StatePoint, RepeatedRunsCombineWithTheLargerOfBlockingAndScatterErrors) {
    // Blocking errors 0.01 each, but the runs scatter by 1: the scatter sets the error.
    const auto tables =
        buildModelTables({record(0.64, 1e-3, 10.0, 0.01, 1), record(0.64, 1e-3, 12.0, 0.01, 2)});
    ASSERT_EQ(tables.size(), 1u);
    ASSERT_EQ(tables[0].points.size(), 1u);
    const StatePoint& p = tables[0].points[0];
    EXPECT_EQ(p.runs, 2);
    EXPECT_DOUBLE_EQ(p.sigma.value, 11.0);
    EXPECT_NEAR(p.sigma.error, std::sqrt(2.0 / 2.0), 1e-12); // sd sqrt(2), / sqrt(2)
    EXPECT_DOUBLE_EQ(p.strain, 20.0);
    // Agreeing runs: the propagated blocking error sqrt(0.5^2 + 0.5^2) / 2.
    const auto agree =
        buildModelTables({record(0.64, 1e-3, 10.0, 0.5, 1), record(0.64, 1e-3, 10.01, 0.5, 2)});
    EXPECT_NEAR(agree[0].points[0].sigma.error, std::sqrt(0.5) / 2, 1e-12);
}

TEST(StatePoint, ModelsAreNeverMixed) {
    const auto tables =
        buildModelTables({record(0.64, 1e-3, 1.0, 0.1, 1), record(0.64, 1e-3, 5.0, 0.1, 1, "hertz"),
                          record(0.65, 1e-3, 2.0, 0.1, 1)});
    ASSERT_EQ(tables.size(), 2u);
    EXPECT_EQ(tables[0].model.law, "hertz");
    EXPECT_EQ(tables[1].points.size(), 2u);
    EXPECT_EQ(tables[1].nus(), (std::vector<double>{0.64, 0.65}));
    EXPECT_EQ(tables[1].atGamma(1e-3).size(), 2u);
}

TEST(StatePoint, ATaskSeenTwiceIsOneRun) {
    // One task linked to two campaigns (or read from a database named twice) is one measurement:
    // counting it twice would shrink its error by sqrt(2).
    ResultRecord a = record(0.64, 1e-3, 10.0, 0.5, 1), b = a;
    a.task_hash = b.task_hash = "0123456789abcdef";
    b.campaign = "other";
    const auto tables = buildModelTables({a, b});
    ASSERT_EQ(tables.size(), 1u);
    EXPECT_EQ(tables[0].points[0].runs, 1);
    EXPECT_DOUBLE_EQ(tables[0].points[0].sigma.error, 0.5);
    EXPECT_EQ(tables[0].campaigns, (std::vector<std::string>{"c", "other"}));
}

TEST(StatePoint, CountsTheRunsWhoseErrorsDidNotConverge) {
    ResultRecord a = record(0.64, 1e-3, 10.0, 0.1, 1), b = record(0.64, 1e-3, 10.1, 0.1, 2),
                 c = record(0.64, 1e-3, 9.9, 0.1, 3);
    a.errors_converged = true, b.errors_converged = false, c.errors_converged = false;
    const auto tables = buildModelTables({a, b, c});
    ASSERT_EQ(tables.size(), 1u);
    ASSERT_EQ(tables[0].points.size(), 1u);
    EXPECT_EQ(tables[0].points[0].runs, 3);
    EXPECT_EQ(tables[0].points[0].unconverged_runs, 2);
}

TEST(StatePoint, TheSigmaPiCorrelationOfRepeatedRunsIsThatOfTheirPropagatedErrors) {
    // errors (sigma, pi): run 1 (0.1, 0.2) with rho 0.8, run 2 (0.3, 0.6) with rho 0.5:
    // (0.8 * 0.02 + 0.5 * 0.18) / sqrt((0.01 + 0.09) (0.04 + 0.36)) = 0.106 / 0.2 = 0.53
    ResultRecord a = record(0.64, 1e-3, 10.0, 0.1, 1), b = record(0.64, 1e-3, 10.0, 0.3, 2);
    a.sigma_pi_corr = 0.8, b.sigma_pi_corr = 0.5;
    const auto both = buildModelTables({a, b});
    EXPECT_NEAR(both[0].points[0].sigma_pi_corr, 0.53, 1e-12);
    b.sigma_pi_corr = std::nan("");
    EXPECT_TRUE(std::isnan(buildModelTables({a, b})[0].points[0].sigma_pi_corr))
        << "unknown unless every run has one";
    EXPECT_NEAR(buildModelTables({a})[0].points[0].sigma_pi_corr, 0.8, 1e-15);
}

TEST(StatePoint, ADirectRunsFrictionErrorUsesItsSigmaPiCorrelation) {
    DirectPoint d;
    d.gamma = 1e-3;
    d.sigma = {0.2, 0.002}; // 1%
    d.pi = {1.0, 0.02};     // 2%
    EXPECT_NEAR(d.friction().error, 0.2 * std::hypot(0.01, 0.02), 1e-15) << "unknown";
    d.sigma_pi_corr = 0.75;
    EXPECT_NEAR(d.friction().error, 0.2 * std::sqrt(1e-4 + 4e-4 - 2 * 0.75 * 2e-4), 1e-15);
    d.sigma_pi_corr = 1.0;
    d.sigma.error = 0.004; // fully correlated, equal relative errors: sigma/p is exact
    EXPECT_NEAR(d.friction().error, 0.0, 1e-12);
    // An unknown error stays unknown (std::max(0.0, NaN) made it 0: a perfect sigma/p).
    d.sigma.error = std::nan("");
    EXPECT_TRUE(std::isnan(d.friction().error));
    d.sigma.error = 0.004;
    d.pi.error = std::nan("");
    EXPECT_TRUE(std::isnan(d.friction().error));
}
