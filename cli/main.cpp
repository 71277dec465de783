// jamsweep command-line front end. Library code throws jamsweep::Error; this is the one place that
// turns errors into a one-line message and an exit code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/FillCorrelationsCommand.hpp"
#include "cli/FitCommand.hpp"
#include "cli/InvertCommand.hpp"
#include "cli/QueryCommand.hpp"
#include "cli/ReportCommand.hpp"
#include "cli/RunCommand.hpp"
#include "cli/SimulateCommand.hpp"
#include "cli/SlurmCommand.hpp"
#include "cli/StatusCommand.hpp"
#include "cli/TopUpCommand.hpp"
#include "engine/Error.hpp"
#include "jamsweep_version.hpp"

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
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "jamsweep: error: %s\n", e.what());
        return 2;
    } catch (const jamsweep::Error& e) {
        std::fprintf(stderr, "jamsweep: error: %s\n", e.what());
        return e.exitCode();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "jamsweep: internal error: %s\n", e.what());
        return 1;
    }
    return exit_code;
}
