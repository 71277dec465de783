#include "cli/ReportCommand.hpp"

#include <cstdio>

#include "analysis/Report.hpp"
#include "cli/AnalysisArguments.hpp"
#include "cli/DatabaseArgument.hpp"
#include "jamsweep_version.hpp"

namespace jamsweep::cli {

void addReportCommand(CLI::App& app) {
    auto args = std::make_shared<AnalysisArguments>();
    auto out = std::make_shared<std::string>();
    auto gnuplot = std::make_shared<std::string>("gnuplot");
    CLI::App* cmd = app.add_subcommand(
        "report", "The paper's figures (PNG, via gnuplot), their CSVs and report.md");
    addAnalysisArguments(cmd, *args, AnalysisFlags::WindowAndPressures);
    cmd->add_option("--out", *out, "Directory to write into (created if missing)")->required();
    cmd->add_option("--gnuplot", *gnuplot, "The gnuplot program")->capture_default_str();
    cmd->callback([args, out, gnuplot]() {
        analysis::ReportOptions o;
        o.databases = args->databases();
        o.out_dir = *out;
        o.analysis = args->resolved();
        o.code_version = JAMSWEEP_VERSION;
        o.gnuplot = *gnuplot;
        const analysis::ReportSummary s = analysis::writeReport(o);
        if (!s.gnuplot_problem.empty())
            std::fprintf(stderr, "jamsweep: warning: no figures: %s; wrote the data and scripts\n",
                         s.gnuplot_problem.c_str());
        for (const std::string& p : s.figure_problems)
            std::fprintf(stderr, "jamsweep: warning: %s\n", p.c_str());
        std::printf("wrote %zu figures and %zu data files to %s; open %s/report.md\n",
                    s.figures.size(), s.data_files.size(), out->c_str(), out->c_str());
    });
}

} // namespace jamsweep::cli
