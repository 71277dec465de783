#include "cli/FillCorrelationsCommand.hpp"

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/NumberText.hpp"
#include "cli/DatabaseArgument.hpp"
#include "cli/NumberValidators.hpp"
#include "cli/StopSignal.hpp"
#include "engine/Error.hpp"
#include "jamsweep_version.hpp"
#include "store/ResultReader.hpp"
#include "store/ResultStore.hpp"
#include "store/RunsDirectory.hpp"
#include "sweep/CorrelationFill.hpp"
#include "sweep/CorrelationRerun.hpp"

namespace jamsweep::cli {

namespace {

// The fill itself: every lock first (a database that a campaign is running refuses the lot,
// unchanged; after reruns, saying how to finish), then each database's plan, written when there
// is something to write.
void fillDatabases(const std::vector<std::filesystem::path>& paths, bool after_reruns) {
    std::vector<std::unique_ptr<ProcessLock>> locks;
    for (const std::filesystem::path& p : paths) {
        try {
            locks.push_back(ResultStore::lockForWriting(p));
        } catch (const Error&) {
            if (after_reruns)
                std::fprintf(stderr, "jamsweep: the reruns' run files are written; fill them in "
                                     "with `jamsweep fill-correlations` once the database is "
                                     "free\n");
            throw;
        }
    }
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
}

struct RerunArguments {
    bool rerun = false, dry_run = false;
    RerunSelection selection;
    double checkpoint_interval_s = 120.0;
    int threads = 0;
};

std::string describe(const TaskSpec& spec) {
    const SimulationConfig& c = spec.config;
    char text[160];
    if (c.ensemble == Ensemble::ConstantPressure)
        std::snprintf(text, sizeof text, "%s Pi*=%.6g Gamma=%.6g seed=%llu",
                      std::string(lawName(c.law)).c_str(), c.pi_target, c.shear_rate,
                      static_cast<unsigned long long>(c.seed));
    else
        std::snprintf(text, sizeof text, "%s nu=%.6g Gamma=%.6g seed=%llu",
                      std::string(lawName(c.law)).c_str(), c.nu, c.shear_rate,
                      static_cast<unsigned long long>(c.seed));
    return text;
}

// ", Gamma >= 0.0001, nu in [0.63, 0.645], at most 5e+10 particle-steps": the selection, for the
// plan's line.
std::string describe(const RerunSelection& s) {
    std::string out;
    const auto range = [&out](const char* name, const std::optional<double>& lo,
                              const std::optional<double>& hi) {
        char text[96];
        if (lo && hi)
            std::snprintf(text, sizeof text, ", %s in [%.6g, %.6g]", name, *lo, *hi);
        else if (lo)
            std::snprintf(text, sizeof text, ", %s >= %.6g", name, *lo);
        else if (hi)
            std::snprintf(text, sizeof text, ", %s <= %.6g", name, *hi);
        else
            return;
        out += text;
    };
    range("Gamma", s.gamma_min, s.gamma_max);
    range("nu", s.nu_min, s.nu_max);
    if (s.max_cost > 0.0)
        out += ", at most " + analysis::numberText(s.max_cost, "%.3g") + " particle-steps";
    return out;
}

struct RerunTally {
    bool stopped = false;
    std::size_t failed = 0;
};

// Reruns the results without a correlation whose run files are gone, those of all the databases
// in one pool of workers, cheapest first (so that a database with one rerun does not leave the
// other workers idle), the budget over all of them; holding each database's rerun lock (not its
// campaign lock: it writes run files of finished tasks only, and renames one into place only when
// it reproduced the recorded result).
RerunTally rerunMissing(const std::vector<std::filesystem::path>& paths, const RerunArguments& a) {
    RerunTally tally;
    std::vector<std::unique_ptr<ProcessLock>> locks;
    checkRunsDirectories(paths); // a dry run too: it would be refused
    if (!a.dry_run) {
        for (const std::filesystem::path& p : paths)
            locks.push_back(rerunLock(p));
        for (const std::filesystem::path& p : paths)
            claimRunsDirectory(p);
    }
    // Every database's candidates in range, then the cheapest of them all within the budget.
    RerunSelection in_range = a.selection;
    in_range.max_cost = 0.0;
    std::vector<RerunCandidate> pooled;
    std::vector<std::size_t> owner; // pooled[k] is a rerun of paths[owner[k]]
    std::vector<std::size_t> without(paths.size(), 0), pressure(paths.size(), 0);
    std::vector<std::filesystem::path> runs(paths.size());
    for (std::size_t k = 0; k < paths.size(); ++k) {
        std::vector<RerunCandidate> all;
        {
            ResultStore ro = ResultStore::openForReading(paths[k]);
            runs[k] = ro.runsDirectory();
            all = planCorrelationFill(ro).rerunnable;
        }
        without[k] = all.size();
        if (a.selection.nu_min || a.selection.nu_max)
            pressure[k] = static_cast<std::size_t>(
                std::count_if(all.begin(), all.end(), [](const RerunCandidate& c) {
                    return c.spec.config.ensemble == Ensemble::ConstantPressure;
                }));
        for (RerunCandidate& c : selectReruns(std::move(all), in_range)) {
            pooled.push_back(std::move(c));
            owner.push_back(k);
        }
    }
    // Cheapest first over all the databases (equal costs in the databases' order), then the budget.
    std::vector<std::size_t> order(pooled.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return pooled[x].spec.cost < pooled[y].spec.cost;
    });
    std::vector<RerunCandidate> chosen;
    std::vector<std::filesystem::path> chosen_runs;
    std::vector<std::size_t> chosen_owner;
    double left = a.selection.max_cost;
    for (std::size_t k : order) {
        if (a.selection.max_cost > 0.0) {
            if (pooled[k].spec.cost > left) break; // the rest cost more still
            left -= pooled[k].spec.cost;
        }
        chosen.push_back(pooled[k]);
        chosen_runs.push_back(runs[owner[k]]);
        chosen_owner.push_back(owner[k]);
    }
    RerunSelection ranges = a.selection; // the plan lines: the budget is said once, for all
    ranges.max_cost = 0.0;
    double total = 0.0;
    for (const RerunCandidate& c : chosen)
        total += c.spec.cost;
    for (std::size_t k = 0; k < paths.size(); ++k) {
        std::size_t n = 0;
        double cost = 0.0;
        for (std::size_t i = 0; i < chosen.size(); ++i)
            if (chosen_owner[i] == k) ++n, cost += chosen[i].spec.cost;
        const std::string left_out = pressure[k] > 0
                                         ? "; " + std::to_string(pressure[k]) +
                                               " constant-pressure tasks left out by the nu bounds"
                                         : std::string();
        std::printf("%s: %zu results without a Sigma-Pi correlation have no run file holding "
                    "them; %s %zu (%.3g particle-steps%s), cheapest first%s\n",
                    paths[k].c_str(), without[k], a.dry_run ? "would rerun" : "rerunning", n, cost,
                    describe(ranges).c_str(), left_out.c_str());
        if (a.dry_run)
            for (std::size_t i = 0; i < chosen.size(); ++i)
                if (chosen_owner[i] == k)
                    std::printf("  %s (%.3g particle-steps)\n", describe(chosen[i].spec).c_str(),
                                chosen[i].spec.cost);
    }
    if (paths.size() > 1 || a.selection.max_cost > 0.0) {
        const std::string budget = a.selection.max_cost > 0.0
                                       ? ", within the budget of " +
                                             analysis::numberText(a.selection.max_cost, "%.3g") +
                                             " particle-steps"
                                       : std::string();
        std::printf("in all: %zu reruns (%.3g particle-steps%s), cheapest first over all\n",
                    chosen.size(), total, budget.c_str());
    }
    if (a.dry_run || chosen.empty()) return tally;
    std::fflush(stdout);
    const std::atomic<bool>* stop = &installStopHandlers();
    TaskRunOptions options;
    options.checkpoint_interval_s = a.checkpoint_interval_s;
    options.code_version = JAMSWEEP_VERSION;
    options.stop = stop;
    const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
    const auto done = [&](const RerunCandidate& c, const RerunOutcome& o) {
        const char* what = "";
        switch (o.kind) {
        case RerunOutcome::Kind::Reproduced:
            what = "reproduced the recorded result";
            break;
        case RerunOutcome::Kind::Differs:
            what = "DID NOT reproduce the recorded result (nothing kept)";
            break;
        case RerunOutcome::Kind::Failed:
            what = "failed";
            ++tally.failed;
            break;
        case RerunOutcome::Kind::Interrupted:
            what = "interrupted (its checkpoint is kept)";
            break;
        case RerunOutcome::Kind::NotStarted:
            return; // stopped before it: said once, by the caller
        }
        const std::size_t i = static_cast<std::size_t>(&c - chosen.data());
        std::printf("  rerun %s [%s]: %s%s%s (%.0f s)\n", describe(c.spec).c_str(),
                    paths[chosen_owner[i]].filename().c_str(), what, o.error.empty() ? "" : ": ",
                    o.error.c_str(), o.wall_s);
        std::fflush(stdout);
    };
    rerunTasks(chosen, chosen_runs, threads, options, done);
    tally.stopped = stop->load();
    return tally;
}

} // namespace

void addFillCorrelationsCommand(CLI::App& app, int& exit_code) {
    auto targets = std::make_shared<std::vector<std::string>>();
    auto rerun = std::make_shared<RerunArguments>();
    CLI::App* cmd = app.add_subcommand(
        "fill-correlations",
        "Recompute the Sigma-Pi correlation of finished results that lack it from their run files");
    cmd->add_option("targets", *targets, "Campaign files (.toml) or databases")->required();
    CLI::Option* rerun_flag = cmd->add_flag(
        "--rerun", rerun->rerun,
        "First rerun the finished tasks whose run files are gone (or do not hold the result), to "
        "write them again. A run is bitwise reproducible for a given build, and other builds and "
        "machines often reproduce it: only a rerun that reproduces the recorded means and errors "
        "bit for bit is kept and fills anything. The reruns need no campaign lock (they can run "
        "beside a campaign; mind --threads), the fill that follows does");
    cmd->add_option("--gamma-min", rerun->selection.gamma_min,
                    "With --rerun: only tasks at Gamma >= this")
        ->needs(rerun_flag);
    cmd->add_option("--gamma-max", rerun->selection.gamma_max,
                    "With --rerun: only tasks at Gamma <= this")
        ->needs(rerun_flag);
    cmd->add_option("--nu-min", rerun->selection.nu_min,
                    "With --rerun: only constant-volume tasks at nu >= this (constant-pressure "
                    "tasks, whose nu is not set, are left out)")
        ->needs(rerun_flag);
    cmd->add_option("--nu-max", rerun->selection.nu_max,
                    "With --rerun: only constant-volume tasks at nu <= this (constant-pressure "
                    "tasks are left out)")
        ->needs(rerun_flag);
    cmd->add_option(
           "--max-particle-steps", rerun->selection.max_cost,
           "With --rerun: at most this many particle-steps of reruns, cheapest first, over all the "
           "databases given (their reruns share one pool of workers)")
        ->check(positiveNumber())
        ->needs(rerun_flag);
    cmd->add_option("--threads", rerun->threads,
                    "With --rerun: reruns at a time (default: all cores; beside a running "
                    "campaign, fewer)")
        ->check(positiveInteger())
        ->needs(rerun_flag);
    cmd->add_option("--checkpoint-interval", rerun->checkpoint_interval_s,
                    "With --rerun: seconds between a rerun's checkpoints (default 120)")
        ->check(positiveNumber())
        ->needs(rerun_flag);
    cmd->add_flag("--dry-run", rerun->dry_run,
                  "With --rerun: list the reruns and their cost, and run or fill nothing")
        ->needs(rerun_flag);
    cmd->callback([targets, rerun, &exit_code]() {
        std::vector<std::filesystem::path> paths;
        for (const std::string& t : *targets)
            paths.push_back(resolveDatabase(t, ""));
        paths = distinctDatabases(paths);
        // Each must be a jamsweep database already: refused before anything is created beside it.
        for (const std::filesystem::path& p : paths)
            ResultStore::openForReading(p);
        validateSelection(rerun->selection); // refused before anything is done
        if (!rerun->rerun) {
            fillDatabases(paths, false);
            return;
        }
        const RerunTally tally = rerunMissing(paths, *rerun);
        if (tally.stopped) {
            std::fprintf(stderr, "jamsweep: stopped; the reruns' checkpoints are kept, and the "
                                 "same command continues them\n");
            exit_code = 128 + (stopSignal() ? stopSignal() : 2);
            return;
        }
        if (rerun->dry_run) return;
        fillDatabases(paths, true);
        if (tally.failed > 0) {
            std::fprintf(stderr, "jamsweep: %zu rerun(s) failed (above)\n", tally.failed);
            exit_code = static_cast<int>(ErrorCode::RunFailed);
        }
    });
}

} // namespace jamsweep::cli
