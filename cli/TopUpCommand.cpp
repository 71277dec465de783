#include "cli/TopUpCommand.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <system_error>

#include "analysis/TopUpPlan.hpp"
#include "cli/AnalysisArguments.hpp"
#include "cli/NumberValidators.hpp"
#include "cli/ShellWord.hpp"
#include "engine/Error.hpp"
#include "jamsweep_version.hpp"
#include "store/ResultReader.hpp"
#include "store/TaskListing.hpp"
#include "store/UtcTime.hpp"
#include "sweep/Campaign.hpp"

namespace jamsweep::cli {

namespace {

struct TopUpArguments {
    AnalysisArguments analysis;
    analysis::TopUpOptions plan;
    std::string out, name;
    double checkpoint_interval_s = 0;
};

// The shortest text that reads back as the same double (TOML floats are IEEE doubles).
std::string exact(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string percent(double rel) {
    char buf[32];
    if (std::isnan(rel)) return "no error";
    std::snprintf(buf, sizeof buf, std::isfinite(rel) ? "%.1f%%" : "infinite", 100.0 * rel);
    return buf;
}

std::string pointLine(const analysis::TopUpPoint& p) {
    char buf[240];
    std::snprintf(buf, sizeof buf, "nu %g, Gamma %g: Sigma %s, Pi %s, %d run%s", p.nu, p.gamma,
                  percent(p.sigma_rel).c_str(), percent(p.pi_rel).c_str(), p.runs,
                  p.runs == 1 ? "" : "s");
    std::string s = buf;
    // A seed scatter is planned on over c4(n), not times the safety factor (TopUpOptions).
    if (p.planned_on_scatter)
        s += " (planned on their scatter / c4: " + percent(p.planned_rel) + ")";
    if (p.queued > 0) s += " + " + std::to_string(p.queued) + " queued";
    s += " -> " + std::to_string(p.runsInAll()) + " in all (+" +
         std::to_string(p.new_seeds.size()) + ")";
    if (p.capped())
        s += " (capped by --max-new; about " + std::to_string(p.runs_needed) + " needed)";
    return s;
}

std::string campaignText(const TopUpArguments& a, const analysis::TopUpPlan& plan,
                         const std::string& name) {
    char head[400];
    std::snprintf(head, sizeof head,
                  "# Model: %s. %zu of %zu state points have a relative error of Sigma or Pi\n"
                  "# above %g%% (the runs' errors x %g, or a seed scatter / c4(n), the larger, "
                  "before\n# counting); %zu new runs, %.3g particle-steps.\n",
                  analysis::describe(plan.model).c_str(), plan.points.size(), plan.points_checked,
                  100.0 * a.plan.target, a.plan.safety, plan.newRuns(), plan.cost);
    std::string sources;
    for (const std::filesystem::path& db : a.analysis.databases())
        sources += "\n#   " + db.string();
    std::string s = "# Written by `jamsweep topup` (jamsweep " + std::string(JAMSWEEP_VERSION) +
                    ") on " + utcNow("%Y-%m-%d %H:%M UTC") + " from:" + sources + "\n" + head;
    for (const analysis::TopUpPoint& p : plan.points)
        s += "#   " + pointLine(p) + "\n";
    s += "# Run it as any campaign (jamsweep run FILE); fit and report combine its runs with the\n"
         "# earlier ones when given both databases. Errors are taken to fall as 1/sqrt(runs).\n\n";
    s += "[campaign]\nname = \"" + name + "\"\n";
    char description[200];
    std::snprintf(description, sizeof description,
                  "More seeds where Sigma or Pi is above %g%% (%s)", 100.0 * a.plan.target,
                  analysis::describe(plan.model).c_str());
    s += "description = \"" + std::string(description) + "\"\n\n";
    s += "[model]\nlaw = \"" + plan.model.law + "\"\nn = " + std::to_string(plan.model.n) +
         "\neta = " + exact(plan.model.eta) + "\n\n";
    s += "[run]\ndt = " + exact(plan.model.dt) +
         "\nequilibrate_strain = " + exact(plan.equilibrate_strain) +
         "\nproduction_strain = " + exact(plan.production_strain) + "\n";
    if (a.checkpoint_interval_s > 0)
        s += "checkpoint_interval_s = " + exact(a.checkpoint_interval_s) + "\n";
    s += "\n[grid]\npoints = [\n";
    for (const analysis::TopUpPoint& p : plan.points) {
        if (p.new_seeds.empty()) continue; // its queued tasks bring enough
        std::string seeds;
        for (std::uint64_t seed : p.new_seeds)
            seeds += (seeds.empty() ? "" : ", ") + std::to_string(seed);
        s += "    { nu = " + exact(p.nu) + ", gamma = " + exact(p.gamma) + ", seeds = [" + seeds +
             "] },\n";
    }
    return s + "]\n";
}

// Writes text to a new file `out`, never replacing one: a private temporary beside it is filled
// and flushed, then hard-linked to `out` (link fails if `out` exists, with no window for a race)
// and removed.
void writeNewFile(const std::filesystem::path& out, const std::string& text) {
    const std::filesystem::path tmp = out.string() + ".topup-" + std::to_string(getpid()) + ".tmp";
    std::error_code ec;
    {
        std::ofstream f(tmp, std::ios::out | std::ios::trunc);
        f << text;
        if (!f.flush()) {
            std::filesystem::remove(tmp, ec);
            throw Error(ErrorCode::Storage, out.string() + ": cannot write the campaign file");
        }
    }
    const int linked = link(tmp.c_str(), out.c_str());
    const int link_errno = errno;
    std::filesystem::remove(tmp, ec);
    if (linked != 0)
        throw Error(link_errno == EEXIST ? ErrorCode::InvalidInput : ErrorCode::Storage,
                    "out: " + out.string() +
                        (link_errno == EEXIST ? " exists; topup never overwrites a file"
                                              : ": cannot write the campaign file (" +
                                                    std::string(std::strerror(link_errno)) + ")"));
}

void run(const TopUpArguments& a) {
    const std::filesystem::path out = a.out;
    std::error_code ec;
    if (std::filesystem::exists(out, ec))
        throwInvalid("out: " + out.string() +
                     " exists; topup never overwrites a file (remove it or choose another)");
    // A missing directory is bad input: say so before planning, not after.
    const std::filesystem::path dir = out.parent_path().empty() ? "." : out.parent_path();
    if (!std::filesystem::is_directory(dir, ec))
        throwInvalid("out: " + dir.string() + " is not a directory");
    const std::string name = a.name.empty() ? out.stem().string() : a.name;
    if (const std::string problem = campaignNameProblem(name); !problem.empty())
        throwInvalid((a.name.empty() ? "out: the file's stem is the campaign name, which "
                                     : "name: the campaign name ") +
                     problem + (a.name.empty() ? " (give --name)" : ""));
    const std::vector<std::filesystem::path> databases = a.analysis.databases();
    // A campaign run into a database that holds one of the same name would replace its text.
    for (const std::filesystem::path& db : distinctDatabases(databases)) {
        ResultStore store = ResultStore::openForReading(db);
        for (const StoredCampaign& c : store.campaigns())
            if (c.name == name)
                throwInvalid("name: " + db.string() + " already holds a campaign '" + name +
                             "'; choose another with --name");
    }
    const analysis::TopUpPlan plan =
        analysis::planTopUp(a.analysis.records(), listTasks(databases), a.plan);
    std::printf(
        "%s: %zu of %zu state points above %g%%%s\n", analysis::describe(plan.model).c_str(),
        plan.points.size(), plan.points_checked, 100.0 * a.plan.target,
        a.plan.safety > 1.0
            ? (" (the runs' errors x " + number(a.plan.safety) + ", seed scatters / c4)").c_str()
            : "");
    for (const analysis::TopUpPoint& p : plan.points)
        std::printf("  %s\n", pointLine(p).c_str());
    if (plan.pointsWithNewRuns() == 0) {
        std::printf(plan.points.empty()
                        ? "nothing to top up; no file written\n"
                        : "their queued tasks bring the runs they need; no file written\n");
        return;
    }
    const std::string text = campaignText(a, plan, name);
    // The file must be one jamsweep runs: parse it and expand every task before writing it.
    expandTasks(parseCampaign(text, out.string()));
    writeNewFile(out, text);
    std::printf("wrote %s: %zu new runs, %.3g particle-steps. Run it with:\n  jamsweep run %s\n",
                out.c_str(), plan.newRuns(), plan.cost, shellWord(out.string()).c_str());
}

} // namespace

void addTopUpCommand(CLI::App& app) {
    auto a = std::make_shared<TopUpArguments>();
    CLI::App* cmd = app.add_subcommand(
        "topup", "Write a campaign that adds seeds where Sigma or Pi is above a relative error");
    addAnalysisArguments(cmd, a->analysis, AnalysisFlags::SourcesOnly);
    cmd->add_option("--out", a->out, "Campaign file to write (never overwritten)")->required();
    cmd->add_option("--target", a->plan.target, "Relative error of Sigma and Pi to reach")
        ->capture_default_str();
    cmd->add_option("--safety", a->plan.safety,
                    "Multiply the runs' own errors by this before counting runs (>= 1; "
                    "single-run errors measured 1.1-1.4x small); a scatter of seeds is divided "
                    "by c4(n) instead, and the larger counts")
        ->capture_default_str();
    cmd->add_option("--max-new", a->plan.max_new_runs, "New runs per state point at most")
        ->capture_default_str();
    cmd->add_option("--law", a->plan.law, "The contact law to top up (when the results hold more)");
    cmd->add_option("--name", a->name, "Campaign name (default: the file's stem)");
    cmd->add_option("--checkpoint-interval", a->checkpoint_interval_s,
                    "run.checkpoint_interval_s of the new campaign (default: the campaign default)")
        ->check(positiveNumber());
    cmd->callback([a]() { run(*a); });
}

} // namespace jamsweep::cli
