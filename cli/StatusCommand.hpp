#pragma once
// `jamsweep status FILE|DB`: task counts by status per campaign, the ETA, and recent failures.
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

void addStatusCommand(CLI::App& app);

} // namespace jamsweep::cli
