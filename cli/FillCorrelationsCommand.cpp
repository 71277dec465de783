#include "cli/FillCorrelationsCommand.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/DatabaseArgument.hpp"
#include "engine/Error.hpp"
#include "store/ResultReader.hpp"
#include "store/ResultStore.hpp"
#include "sweep/CorrelationFill.hpp"

namespace jamsweep::cli {

void addFillCorrelationsCommand(CLI::App& app) {
    auto targets = std::make_shared<std::vector<std::string>>();
    CLI::App* cmd = app.add_subcommand(
        "fill-correlations",
        "Recompute the Sigma-Pi correlation of finished results that lack it from their run files");
    cmd->add_option("targets", *targets, "Campaign files (.toml) or databases")->required();
    cmd->callback([targets]() {
        std::vector<std::filesystem::path> paths;
        for (const std::string& t : *targets)
            paths.push_back(resolveDatabase(t, ""));
        paths = distinctDatabases(paths);
        // Each must be a jamsweep database already: refused before anything is created beside it.
        for (const std::filesystem::path& p : paths)
            ResultStore::openForReading(p);
        // Every lock first: a database that a campaign is running refuses the lot, unchanged.
        std::vector<std::unique_ptr<ProcessLock>> locks;
        for (const std::filesystem::path& p : paths)
            locks.push_back(ResultStore::lockForWriting(p));
        for (std::size_t k = 0; k < paths.size(); ++k) {
            CorrelationFillPlan plan;
            std::int64_t version = 0;
            {
                ResultStore ro = ResultStore::openForReading(paths[k]);
                version = ro.schemaVersion();
                plan = planCorrelationFill(ro);
            }
            // Written only when there is something to write: a database older than schema 6 is
            // migrated then (an older jamsweep refuses it afterwards), and left as it is otherwise.
            if (!plan.fills.empty()) {
                ResultStore store = ResultStore::openForWriting(paths[k], std::move(locks[k]));
                applyCorrelationFill(store, plan);
            }
            std::printf(
                "%s: %zu of %lld results without a Sigma-Pi correlation filled from their run "
                "files (%lld without a run file, %lld unusable, %lld not holding the recorded "
                "result, %lld whose samples did not reproduce the run, %lld with too few blocks "
                "for one)%s\n",
                paths[k].c_str(), plan.fills.size(), static_cast<long long>(plan.without),
                static_cast<long long>(plan.no_file), static_cast<long long>(plan.unusable),
                static_cast<long long>(plan.not_final), static_cast<long long>(plan.not_matching),
                static_cast<long long>(plan.no_correlation),
                !plan.fills.empty() && version < kSchemaVersion
                    ? ("; migrated from schema " + std::to_string(version) + " to " +
                       std::to_string(kSchemaVersion))
                          .c_str()
                    : "");
        }
    });
}

} // namespace jamsweep::cli
