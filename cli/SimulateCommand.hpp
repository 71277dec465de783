#pragma once
// `jamsweep simulate`: one constant-volume point, printed as text or one JSON object.
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

void addSimulateCommand(CLI::App& app);

} // namespace jamsweep::cli
