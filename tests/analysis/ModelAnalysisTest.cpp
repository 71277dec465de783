// What analyse() adds on top of the single fits: the window scan.
#include "analysis/ModelAnalysis.hpp"

#include <gtest/gtest.h>

#include "tests/analysis/SyntheticTable.hpp"

using namespace jamsweep;
using namespace jamsweep::analysis;

namespace {

ResultRecord record(const StatePoint& p, int k) {
    ResultRecord r;
    r.campaign = "synthetic";
    r.law = "linear";
    r.task_hash = "h" + std::to_string(k);
    r.n = 1728, r.eta = 1.0, r.dt = 0.05;
    r.nu = p.nu, r.gamma = p.gamma, r.seed = 1;
    r.sigma = p.sigma, r.pi = p.pi, r.temperature = p.temperature;
    r.coordination = p.coordination, r.dissipation = p.dissipation;
    r.strain = 10;
    return r;
}

} // namespace

TEST(ModelAnalysis, ASparseSlowEndDoesNotStopTheWindowScan) {
    // The synthetic grid (1e-5 .. 1e-1, seven windows of three or more Gamma) plus one lone run
    // at Gamma = 1e-7: its window, 1e-7 .. 1e-5, holds two Gamma and is skipped, and the seven
    // after it are all there, each with the exact nu_c.
    const test::SyntheticModel m;
    std::vector<ResultRecord> records;
    int k = 0;
    for (const StatePoint& p : test::syntheticTable(m, nullptr).points)
        records.push_back(record(p, k++));
    StatePoint lone = test::syntheticTable(m, nullptr).points.front();
    lone.gamma = 1e-7;
    records.push_back(record(lone, k++));
    AnalysisOptions o;
    o.invert = false;
    const std::vector<ModelAnalysis> all = analyse(records, o, "test");
    ASSERT_EQ(all.size(), 1u);
    ASSERT_EQ(all[0].windows.size(), 7u);
    EXPECT_NEAR(all[0].windows.front().gamma_lo, 1e-5, 1e-18);
    for (const CriticalPoint& w : all[0].windows) {
        ASSERT_TRUE(w.found) << w.problem;
        EXPECT_NEAR(w.nu_c, m.nu_c, 1e-9);
    }
}

TEST(ModelAnalysis, NuCFromACrossingReachesTheEnergyBalanceWhenAlphaFails) {
    // Sigma has no usable error bar at Gamma = 1e-5 on every nu but one, so the default window
    // (1e-5 .. 1e-3) holds one Sigma flow curve: no Sigma crossing and no alpha, while Pi's
    // crossing still gives nu_c. The energy balance must then be fitted on the two volume
    // fractions nearest that nu_c (0.64 and 0.645 for nu_c = 0.6437), not on every nu.
    const test::SyntheticModel m;
    std::vector<ResultRecord> records;
    int k = 0;
    for (StatePoint p : test::syntheticTable(m, nullptr).points) {
        if (std::abs(p.gamma - 1e-5) < 1e-12 && std::abs(p.nu - 0.62) > 1e-9)
            p.sigma.error = std::nan("");
        records.push_back(record(p, k++));
    }
    AnalysisOptions o;
    o.invert = false;
    const std::vector<ModelAnalysis> all = analyse(records, o, "test");
    ASSERT_EQ(all.size(), 1u);
    const ModelAnalysis& a = all[0];
    EXPECT_FALSE(a.critical.found);
    EXPECT_FALSE(a.critical.from_sigma.found);
    ASSERT_TRUE(a.critical.from_pi.found) << a.critical.from_pi.problem;
    EXPECT_NE(a.critical.problem.find("but no alpha"), std::string::npos) << a.critical.problem;
    EXPECT_NEAR(a.critical.nu_c, m.nu_c, 1e-9);
    EXPECT_TRUE(a.energy.near_nu_c);
    ASSERT_EQ(a.energy.fit_nus.size(), 2u);
    EXPECT_NEAR(a.energy.fit_nus[0], 0.64, 1e-12);
    EXPECT_NEAR(a.energy.fit_nus[1], 0.645, 1e-12);
    // Without the crossing's nu_c it would have been every nu (the case this guards against).
    const EnergyBalance every = energyBalance(a.table, std::nullopt);
    EXPECT_FALSE(every.near_nu_c);
    EXPECT_EQ(every.fit_nus.size(), 11u);
}
