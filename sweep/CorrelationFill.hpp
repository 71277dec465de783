#pragma once
// Fills in the Sigma-Pi correlation of finished results recorded without it (before schema 6, or
// continued from a checkpoint written before the co-moments were kept) from their run files:
// each file's production samples are replayed through the engine's blocking, and the value is
// taken only if the file ends at the task's last step, its accumulators hold the recorded means
// of Sigma and Pi, and the replay reproduces them bit for bit, so it is exactly what the run would
// have recorded.
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/BlockingCovariance.hpp"
#include "engine/SimulationSnapshot.hpp"
#include "store/ResultStore.hpp"
#include "store/RunFile.hpp"

namespace jamsweep {

// A finished result without the correlation whose run file is gone, or does not hold the result
// (an interrupted rerun's): a rerun of the task can write it again (sweep/CorrelationRerun.hpp).
struct RerunCandidate {
    std::int64_t task = 0;
    TaskSpec spec;
    RecordedMeans recorded; // the means and errors of Sigma and Pi a rerun must reproduce
};

// Whether a run's estimates of Sigma and Pi are, bit for bit, those the database recorded: the
// means, and the errors where recorded (which the blocking level the correlation is taken at
// goes with: a build with another error rule would reproduce the means but not these).
bool holdsRecorded(const Estimate& sigma, const Estimate& pi, const RecordedMeans& recorded);

// What a fill would do, found without writing anything.
struct CorrelationFillPlan {
    std::vector<std::pair<std::int64_t, double>> fills; // task id, correlation
    std::vector<RerunCandidate> rerunnable;             // the no_file and not_final ones
    std::int64_t without = 0;                           // finished results that lack it
    std::int64_t no_file = 0;      // no run file (another machine's, or deleted)
    std::int64_t unusable = 0;     // unreadable, another task's, or in no campaign
    std::int64_t not_final = 0;    // the file does not hold the recorded result (a partial run, or
                                   // another build's whose means or errors differ)
    std::int64_t not_matching = 0; // the replay did not reproduce the run's accumulators
    std::int64_t no_correlation = 0; // reproduced, but too few blocks for a correlation
};

// The correlation a run would have recorded, from its samples (those after the equilibration
// steps) and its end state; `matches` false when the samples do not reproduce the state's
// accumulators.
ReplayedCorrelation correlationFromSeries(const TimeSeries& series,
                                          std::uint64_t equilibration_steps,
                                          const SimulationSnapshot& end);

// Reads the store (open for reading or writing, schema 1 and on) and the run files beside it.
CorrelationFillPlan planCorrelationFill(ResultStore& store);
// Writes the plan's values (and the friction errors they narrow), one transaction per result. The
// store must be open for writing, its lock held since the plan was made.
void applyCorrelationFill(ResultStore& store, const CorrelationFillPlan& plan);

} // namespace jamsweep
