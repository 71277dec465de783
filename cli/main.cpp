// jamsweep command-line front end. Library code throws jamsweep::Error; this is the one place that
// turns errors into a one-line message and an exit code.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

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
    // same on each, and rank 0 alone says it. The others exit with the same code, but only after
    // a pause: a launcher ends the whole job at the first non-zero exit, and a rank that left
    // first could take rank 0 down before its message was out. Rank 0 exits at once, and the
    // launcher then ends the waiting ranks.
    const auto launched = jamsweep::cli::launcherRank();
    const bool quiet_rank = launched && launched->rank != 0;
    auto quietExit = [](int code) {
        std::this_thread::sleep_for(std::chrono::seconds(10));
        return code;
    };
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11 checks for missing required arguments before unknown ones (`run --bogus` would
        // say "files is required"), but it has set the unknown ones aside by then.
        std::string message = e.what();
        if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
            if (const std::vector<std::string> extras = app.remaining(true); !extras.empty())
                message = "The following argument was not expected: " + extras.front();
        if (quiet_rank) return quietExit(2);
        std::fprintf(stderr, "jamsweep: error: %s\n", message.c_str());
        return 2;
    } catch (const jamsweep::Error& e) {
        // run's bad input (exit 2) is its arguments', alike on every rank (its workers read no
        // files). Any other error may be this rank's own (a node-local path) and is always said.
        const bool run =
            argc > 1 && (std::string(argv[1]) == "run" || std::string(argv[1]) == "resume");
        if (quiet_rank && run && e.code() == jamsweep::ErrorCode::InvalidInput)
            return quietExit(e.exitCode());
        std::fprintf(stderr, "jamsweep: error: %s\n", e.what());
        return e.exitCode();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "jamsweep: internal error: %s\n", e.what());
        return 1;
    }
    return exit_code;
}
