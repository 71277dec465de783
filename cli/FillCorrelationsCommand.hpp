#pragma once
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

// `jamsweep fill-correlations`: the Sigma-Pi correlation of finished results recorded without it,
// recomputed from their run files (sweep/CorrelationFill.hpp); takes each database's lock. With
// --rerun, first reruns the tasks whose run files are gone (sweep/CorrelationRerun.hpp), without
// the lock; a stop signal then sets exit_code to 128 + the signal.
void addFillCorrelationsCommand(CLI::App& app, int& exit_code);

} // namespace jamsweep::cli
