#pragma once
// The options the analysis commands (fit, invert, report) share.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "analysis/ModelAnalysis.hpp"
#include "cli/DatabaseArgument.hpp"
#include "store/ResultReader.hpp"

namespace jamsweep::cli {

struct AnalysisArguments {
    std::vector<std::string> targets, dbs;
    analysis::AnalysisOptions options;
    std::optional<double> gamma_min, gamma_max;

    analysis::AnalysisOptions resolved() const {
        analysis::AnalysisOptions o = options;
        o.critical.gamma_min = gamma_min;
        o.critical.gamma_max = gamma_max;
        o.campaign = campaign();
        return o;
    }

    // Every database named, positionally (campaign files or databases) or with --db. A campaign
    // file names its default database (<name>.sqlite beside it); given with --db, as for run,
    // query and status, its database is the --db one, and its campaign's results are read.
    std::vector<std::filesystem::path> databases() const {
        std::vector<std::filesystem::path> out;
        std::size_t files = 0;
        for (const std::string& t : targets) {
            if (isCampaignFile(t) && !dbs.empty())
                ++files;
            else
                out.push_back(resolveDatabase(t, ""));
        }
        if (files > 0 && dbs.size() > 1)
            throwInvalid("db: with a campaign file, --db is its database: give one, not " +
                         std::to_string(dbs.size()));
        if (files > 1)
            throwInvalid("db: with --db give one campaign file (its campaign's results are read "
                         "from the database), not " +
                         std::to_string(files));
        // The file's campaign selects the rows of every database read: another one beside it
        // would be filtered by a campaign it may not hold.
        if (files > 0 && !out.empty())
            throwInvalid("db: a campaign file with --db reads that campaign from the --db "
                         "database; give " +
                         out.front().string() + " in another command, or use --campaign");
        for (const std::string& d : dbs)
            out.emplace_back(d);
        if (out.empty()) throwInvalid("give a campaign file or a database (or --db)");
        return out;
    }

    // --campaign, or the campaign of a campaign file given with --db.
    std::string campaign() const {
        if (dbs.empty()) return options.campaign;
        for (const std::string& t : targets) {
            if (!isCampaignFile(t)) continue;
            const std::string name = loadCampaign(t).name;
            if (!options.campaign.empty() && options.campaign != name)
                throwInvalid("campaign: " + options.campaign + " is not the campaign of " + t +
                             " (" + name + ")");
            return name;
        }
        return options.campaign;
    }

    std::vector<ResultRecord> records() const { return readResults(databases(), campaign()); }

    std::string source() const {
        const auto d = databases();
        return d.size() == 1 ? d[0].string() : "the databases";
    }
};

// Which options a command takes besides its sources: the Gamma window of nu_c and the exponents
// (fit, report), the inversion's pressures and I window (invert, report).
enum class AnalysisFlags { SourcesOnly, Window, Pressures, WindowAndPressures };

inline void addAnalysisArguments(CLI::App* cmd, AnalysisArguments& a, AnalysisFlags flags) {
    cmd->add_option("targets", a.targets,
                    "Campaign files (.toml) or databases; their results are combined");
    cmd->add_option("--db", a.dbs,
                    "Results database (repeatable); with a campaign file, that file's database "
                    "(one), of which its campaign's results are read");
    cmd->add_option("--campaign", a.options.campaign, "Only this campaign's results");
    // topup has a --law of its own (the law to top up).
    if (flags != AnalysisFlags::SourcesOnly)
        cmd->add_option("--law", a.options.law, "Only this contact law's results");
    if (flags == AnalysisFlags::Window || flags == AnalysisFlags::WindowAndPressures) {
        cmd->add_option("--gamma-min", a.gamma_min,
                        "Lower end of the low-Gamma window for nu_c and the exponents (default: "
                        "the smallest Gamma)");
        cmd->add_option("--gamma-max", a.gamma_max,
                        "Upper end of the window (default: 100x its lower end)");
    }
    if (flags != AnalysisFlags::Pressures && flags != AnalysisFlags::WindowAndPressures) return;
    cmd->add_option("--pi", a.options.pressures,
                    "Target pressure Pi* of the inversion (repeatable; default: the paper's "
                    "values for the law)");
    cmd->add_option("--i-min", a.options.i_min, "Lower end of the I window of the phi fit")
        ->capture_default_str();
    cmd->add_option("--i-max", a.options.i_max, "Upper end of the I window of the phi fit")
        ->capture_default_str();
}

} // namespace jamsweep::cli
