#pragma once
#include <CLI/CLI.hpp>

namespace jamsweep::cli {

// `jamsweep topup`: a campaign of explicit points that adds seeds where Sigma or Pi is above a
// target relative error (read-only on the databases; writes one new campaign file).
void addTopUpCommand(CLI::App& app);

} // namespace jamsweep::cli
