#pragma once
// `jamsweep query`: the results as a table, CSV or JSON, with filters or read-only SQL. It opens
// the database read-only and never changes it.
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

void addQueryCommand(CLI::App& app);

} // namespace jamsweep::cli
