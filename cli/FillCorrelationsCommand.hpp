#pragma once
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

// `jamsweep fill-correlations`: the Sigma-Pi correlation of finished results recorded without it,
// recomputed from their run files (sweep/CorrelationFill.hpp); takes each database's lock.
void addFillCorrelationsCommand(CLI::App& app);

} // namespace jamsweep::cli
