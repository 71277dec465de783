#pragma once
// Which state points need more runs to reach a target relative error of Sigma and Pi, and with
// which new seeds: the plan behind `jamsweep topup`, which writes it as a campaign of explicit
// points. Errors are taken to fall as 1/sqrt(runs); constant-pressure points are not planned.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/StatePoint.hpp"
#include "store/ResultReader.hpp"
#include "store/TaskListing.hpp"

namespace jamsweep::analysis {

struct TopUpOptions {
    double target = 0.03; // relative error of Sigma and of Pi to reach, in (0, 1)
    // The runs' own (blocking) errors are multiplied by this before the runs are counted (>= 1):
    // single-run blocking errors were measured 1.1-1.4x too small (docs/analysis.md). A scatter
    // of two or more seeds is not a blocking error: it is divided by c4(n) instead, the mean of
    // a sample standard deviation over the true one for n normal values (0.80 for 2, 0.89 for
    // 3), and the larger of the two counts.
    double safety = 1.0;
    int max_new_runs = 8; // per state point, >= 1
    std::string law;      // empty: the records must hold one constant-volume model
};

struct TopUpPoint {
    double nu = 0.0, gamma = 0.0;
    double sigma_rel = 0.0, pi_rel = 0.0; // now (NaN where a run has no error)
    // The larger relative error of Sigma and Pi the runs are counted from: the runs' combined
    // error times the safety factor, or the seeds' scatter over c4(n), whichever is larger.
    double planned_rel = 0.0;
    bool planned_on_scatter = false; // the scatter gave planned_rel
    int runs = 0;                    // finished runs so far
    int queued = 0;      // pending or running tasks of the point, in any campaign (their runs come)
    int runs_needed = 0; // in all, before the max_new_runs cap
    std::vector<std::uint64_t> new_seeds; // the smallest seeds no task of the point has
    int runsInAll() const { return runs + queued + static_cast<int>(new_seeds.size()); }
    bool capped() const { return runsInAll() < runs_needed; }
};

struct TopUpPlan {
    ModelKey model;
    double equilibrate_strain = 0.0, production_strain = 0.0; // the existing runs' protocol
    std::size_t points_checked = 0;
    // Those above the target, by nu then gamma; a point whose queued tasks already bring the runs
    // it needs is listed with no new seeds.
    std::vector<TopUpPoint> points;
    double cost = 0.0; // particle-steps of the new runs: N (strains) / (Gamma dt)
    std::size_t newRuns() const;
    std::size_t pointsWithNewRuns() const;
};

// `tasks`: every task of the databases (listTasks), of every campaign and status; no seed any of
// them has at a point is planned again there, and the pending and running ones in a campaign
// count as runs to come. A result in `records` twice (one task in two databases) is one run. A
// point is planned when the larger of its Sigma and Pi relative errors, times the safety factor, is
// above the target, or when either has no error. Failed tasks are not counted as runs to come
// (resume may retry them; planning again after that sees them). Throws Error(InvalidInput) for
// options out of range, for no constant-volume results, when more than one model matches (naming
// them), and when the points to top up were run with different strains (the new runs must repeat
// the old protocol for their means to combine).
TopUpPlan planTopUp(const std::vector<ResultRecord>& records, const std::vector<ListedTask>& tasks,
                    const TopUpOptions& options);

} // namespace jamsweep::analysis
