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
        for (const std::filesystem::path& p : paths) {
            std::error_code ec;
            if (!std::filesystem::is_regular_file(p, ec)) // never create one
                throw Error(ErrorCode::Storage, p.string() + ": no such database");
        }
        // Every lock first: a database that a campaign is running refuses the lot, unchanged.
        std::vector<std::unique_ptr<ProcessLock>> locks;
        for (const std::filesystem::path& p : paths)
            locks.push_back(ResultStore::lockForWriting(p));
        for (std::size_t k = 0; k < paths.size(); ++k) {
            ResultStore store = ResultStore::openForWriting(paths[k], std::move(locks[k]));
            const CorrelationFillReport r = fillCorrelations(store);
            std::printf("%s: %lld of %lld results without a Sigma-Pi correlation filled from "
                        "their run files (%lld without a run file, %lld unusable, %lld whose "
                        "samples did not reproduce the run)\n",
                        paths[k].c_str(), static_cast<long long>(r.filled),
                        static_cast<long long>(r.without), static_cast<long long>(r.no_file),
                        static_cast<long long>(r.unusable), static_cast<long long>(r.not_matching));
        }
    });
}

} // namespace jamsweep::cli
