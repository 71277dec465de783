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
