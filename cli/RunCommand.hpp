#pragma once
// `jamsweep run FILE` and `jamsweep resume FILE|DB`: run a campaign, continuing whatever an
// earlier process left.
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

void addRunCommands(CLI::App& app, int& exit_code);

} // namespace jamsweep::cli
