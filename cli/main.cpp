// jamsweep command-line front end. Library code throws jamsweep::Error; this is the one place that
// turns errors into a one-line message and an exit code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cli/FillCorrelationsCommand.hpp"
#include "cli/FitCommand.hpp"
#include "cli/InvertCommand.hpp"
#include "cli/LauncherRank.hpp"
#include "cli/QueryCommand.hpp"
#include "cli/ReportCommand.hpp"
#include "cli/RunCommand.hpp"
#include "cli/SimulateCommand.hpp"
#include "cli/SlurmCommand.hpp"
#include "cli/StatusCommand.hpp"
#include "cli/TopUpCommand.hpp"
#include "engine/Error.hpp"
#include "jamsweep_version.hpp"

namespace {

// An option of argv that `command` does not know. CLI11 checks for missing required arguments
// before unknown ones, so `run --bogus` would say "files is required".
std::string unknownOption(const CLI::App& command, int argc, char** argv) {
    for (int i = 2; i < argc; ++i) {
        const std::string token = argv[i];
        if (token == "--") break;
        if (token.size() < 2 || token[0] != '-') continue;
        char* end = nullptr;
        std::strtod(token.c_str(), &end);
        if (*end == '\0') continue; // a negative number, an option's value
        const std::string name = token.substr(0, token.find('='));
        if (command.get_option_no_throw(name) == nullptr) return name;
    }
    return {};
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"jamsweep: parameter sweeps of sheared frictionless granular packings"};
    app.set_version_flag("--version", JAMSWEEP_VERSION);
    app.require_subcommand(1);
    int exit_code = 0;
    jamsweep::cli::addSimulateCommand(app);
    jamsweep::cli::addRunCommands(app, exit_code);
    jamsweep::cli::addStatusCommand(app);
    jamsweep::cli::addQueryCommand(app);
    jamsweep::cli::addFitCommand(app);
    jamsweep::cli::addInvertCommand(app);
    jamsweep::cli::addReportCommand(app);
    jamsweep::cli::addSlurmCommand(app);
    jamsweep::cli::addTopUpCommand(app);
    jamsweep::cli::addFillCorrelationsCommand(app, exit_code);
    // A misspelt command: CLI11 would say "A subcommand is required", as if none was given, and
    // `jamsweep combine --help` would print the top-level help and exit 0.
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
            names += (names.empty() ? "" : ", ") + sub->get_name();
            known = known || sub->get_name() == argv[1];
        }
        if (!known) {
            std::fprintf(stderr, "jamsweep: error: unknown command '%s' (the commands: %s)\n",
                         argv[1], names.c_str());
            return 2;
        }
    }
    // Started by mpirun or srun, every rank parses the same arguments: an error in them is the
    // same on each, and rank 0 alone says it (each rank still exits with its code).
    const auto launched = jamsweep::cli::launcherRank();
    const bool quiet_rank = launched && launched->rank != 0;
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string message = e.what();
        if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && argc > 1)
            if (const std::string unknown = unknownOption(*app.get_subcommand(argv[1]), argc, argv);
                !unknown.empty())
                message = "The following argument was not expected: " + unknown;
        if (!quiet_rank) std::fprintf(stderr, "jamsweep: error: %s\n", message.c_str());
        return 2;
    } catch (const jamsweep::Error& e) {
        // Bad input (exit 2) is the arguments' or the files', alike on every rank; any other
        // error may be this rank's own and is always said.
        if (!(quiet_rank && e.code() == jamsweep::ErrorCode::InvalidInput))
            std::fprintf(stderr, "jamsweep: error: %s\n", e.what());
        return e.exitCode();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "jamsweep: internal error: %s\n", e.what());
        return 1;
    }
    return exit_code;
}
