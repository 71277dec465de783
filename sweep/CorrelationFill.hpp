#pragma once
// Fills in the Sigma-Pi correlation of finished results recorded without it (before schema 6, or
// continued from a checkpoint written before the co-moments were kept) from their run files:
// each file's production samples are replayed through the engine's blocking, and the value is
// taken only if the replay reproduces the run's own accumulators (those of its final checkpoint)
// bit for bit, so it is exactly what the run would have recorded.
#include <cstdint>

#include "engine/SimulationSnapshot.hpp"
#include "store/ResultStore.hpp"
#include "store/RunFile.hpp"

namespace jamsweep {

struct CorrelationFillReport {
    std::int64_t without = 0;      // finished results that lacked it
    std::int64_t filled = 0;       // now have it
    std::int64_t no_file = 0;      // no run file (another machine's, or deleted)
    std::int64_t unusable = 0;     // unreadable, another task's, or without a final checkpoint
    std::int64_t not_matching = 0; // the replay did not reproduce the run's accumulators
};

// The correlation a run would have recorded, from its samples (those after the equilibration
// steps) and its end state; NaN when the samples do not reproduce the state's accumulators.
double correlationFromSeries(const TimeSeries& series, std::uint64_t equilibration_steps,
                             const SimulationSnapshot& end);

// The store must be open for writing (its lock held). Each result is updated in its own
// transaction.
CorrelationFillReport fillCorrelations(ResultStore& store);

} // namespace jamsweep
