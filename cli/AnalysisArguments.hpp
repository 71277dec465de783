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
        return o;
    }

    // Every database named, positionally (campaign files or databases) or with --db.
    std::vector<std::filesystem::path> databases() const {
        std::vector<std::filesystem::path> out;
        for (const std::string& t : targets)
            out.push_back(resolveDatabase(t, ""));
        for (const std::string& d : dbs)
            out.emplace_back(d);
        if (out.empty()) throwInvalid("give a campaign file or a database (or --db)");
        return out;
    }

    std::vector<ResultRecord> records() const { return readResults(databases(), options.campaign); }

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
    cmd->add_option("--db", a.dbs, "Results database (repeatable)");
    cmd->add_option("--campaign", a.options.campaign, "Only this campaign's results");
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
