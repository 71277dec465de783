#include "cli/RunCommand.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "cli/DatabaseArgument.hpp"
#include "cli/LauncherRank.hpp"
#include "cli/LogLine.hpp"
#include "cli/MachineDescription.hpp"
#include "cli/NumberValidators.hpp"
#include "cli/ShellWord.hpp"
#include "cli/StopSignal.hpp"
#include "jamsweep_version.hpp"
#include "store/ProcessRecord.hpp"
#include "store/RunsDirectory.hpp"
#include "sweep/CampaignRun.hpp"
#include "sweep/TaskOrder.hpp"
#ifdef JAMSWEEP_HAVE_MPI
#include "sweep/MpiFarm.hpp"
#include "sweep/MpiSession.hpp"
#endif

namespace jamsweep::cli {

namespace {

struct RunOptions {
    std::vector<std::string> targets; // campaign files, or databases for resume
    std::string db;
    int threads = 0;
    std::string order = "longest-first";
    int max_attempts = 0;
    double checkpoint_interval_s = 0;
    double log_interval_s = kDefaultLogIntervalS;
    bool mpi = false;
    double heartbeat_timeout_s = 120.0;
    std::string command; // as recorded in the database's processes table
};

// Runs the open tasks of the databases: runSweep on this machine (all of them together), or the
// MPI farm.
using SweepFunction = std::function<SweepReport(std::vector<SweepSource>, const SweepOptions&)>;

// One database of a run, with the campaigns that go into it.
struct DatabaseRun {
    std::filesystem::path path;
    std::vector<Campaign> campaigns;
    std::unique_ptr<ResultStore> store;
    std::optional<ProcessRecord> process;
    std::vector<TaskRow> open;
};

// This process's command line as it was typed (program name without its directory), for the
// processes table; empty where /proc is not there.
std::string commandLine() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string out;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= all.size(); ++i) {
        if (i < all.size() && all[i] != '\0') continue;
        std::string arg = all.substr(start, i - start);
        start = i + 1;
        if (arg.empty() && i == all.size()) break;
        if (out.empty()) arg = std::filesystem::path(arg).filename().string();
        if (arg.empty() || arg.find_first_of(" \t'\"") != std::string::npos) arg = "'" + arg + "'";
        out += (out.empty() ? "" : " ") + arg;
    }
    return out;
}

std::string joinTargets(const std::vector<std::string>& targets) {
    std::string out;
    for (const std::string& t : targets)
        out += (out.empty() ? "" : " ") + shellWord(t);
    return out;
}

std::string hostName() {
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

// The same file for two spellings of its path (./a.sqlite and a.sqlite, or a symlink).
std::filesystem::path samePathKey(const std::filesystem::path& p) {
    std::error_code ec;
    const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
    return ec ? std::filesystem::absolute(p) : c;
}

// The databases the targets name, each once and in the order first named: a campaign file goes
// to --db or to the database beside it; for resume, a database brings every campaign stored in
// it, from the text it was run with.
std::vector<std::unique_ptr<DatabaseRun>> collectDatabases(const RunOptions& opt, bool resume) {
    std::vector<std::unique_ptr<DatabaseRun>> runs;
    auto runFor = [&runs](const std::filesystem::path& db) -> DatabaseRun& {
        const std::filesystem::path key = samePathKey(db);
        for (auto& r : runs)
            if (samePathKey(r->path) == key) return *r;
        runs.push_back(std::make_unique<DatabaseRun>());
        runs.back()->path = db;
        return *runs.back();
    };
    // A database holds one text per campaign name: the same one twice is run once; two different
    // ones (an edited file and the text stored from before, or two files of one name) would undo
    // each other's tasks, so they are refused.
    auto add = [](DatabaseRun& r, Campaign c, const std::string& source) {
        for (const Campaign& known : r.campaigns) {
            if (known.name != c.name) continue;
            if (known.text == c.text) return;
            throwInvalid(source + ": campaign '" + c.name + "' is also named by another target " +
                         "for " + r.path.string() + ", with a different text; run them apart");
        }
        r.campaigns.push_back(std::move(c));
    };
    for (const std::string& target : opt.targets) {
        if (isCampaignFile(target) || !resume) {
            Campaign c = loadCampaign(target);
            const std::filesystem::path db =
                opt.db.empty() ? defaultDatabasePath(c) : std::filesystem::path(opt.db);
            add(runFor(db), std::move(c), target);
            continue;
        }
        // --db is the campaign files' database: another database beside it would be ignored.
        if (!opt.db.empty() && samePathKey(target) != samePathKey(opt.db))
            throwInvalid("db: give the database as the target or with --db, not both (" + target +
                         " and " + opt.db + "; --db is the database of the campaign files given)");
        // Before it is read: a read-only connection would leave a -wal and -shm of this
        // process's own beside a database it may not write.
        std::error_code ec;
        if (std::filesystem::exists(target, ec)) ResultStore::refuseUnwritable(target);
        std::vector<Campaign> stored;
        {
            ResultStore store = ResultStore::openForReading(target);
            for (const StoredCampaign& sc : store.campaigns()) {
                Campaign c = parseCampaign(sc.text, sc.file_path.empty() ? sc.name : sc.file_path);
                c.path = sc.file_path;
                stored.push_back(std::move(c));
            }
        }
        if (stored.empty()) throwInvalid(target + ": the database holds no campaign");
        DatabaseRun& r = runFor(target);
        for (Campaign& c : stored)
            add(r, std::move(c), target);
    }
    return runs;
}

std::string resumeHint(const RunOptions& opt) {
    std::string hint = "jamsweep resume " + joinTargets(opt.targets);
    const bool files = std::any_of(opt.targets.begin(), opt.targets.end(), isCampaignFile);
    if (files && !opt.db.empty()) hint += " --db " + shellWord(opt.db);
    if (opt.order != taskOrderName(TaskOrder::LongestFirst)) hint += " --order " + opt.order;
    if (opt.targets.size() > 1 && opt.threads > 0)
        hint += " --threads " + std::to_string(opt.threads);
    return hint;
}

// Every database locked, then opened for writing. Every lock first: a database another process is
// running refuses the whole run before any of the others is created, migrated or written.
void lockAndOpen(std::vector<std::unique_ptr<DatabaseRun>>& dbs) {
    // Each database's run files' directory must be its own (not another database's of the same
    // stem): checked before any lock file is made, and claimed under the locks.
    std::vector<std::filesystem::path> paths;
    for (auto& d : dbs)
        paths.push_back(d->path);
    checkRunsDirectories(paths);
    std::vector<std::unique_ptr<ProcessLock>> locks;
    for (auto& d : dbs)
        locks.push_back(ResultStore::lockForWriting(d->path));
    for (auto& d : dbs)
        claimRunsDirectory(d->path);
    for (std::size_t k = 0; k < dbs.size(); ++k)
        dbs[k]->store = std::make_unique<ResultStore>(
            ResultStore::openForWriting(dbs[k]->path, std::move(locks[k])));
}

// What the campaigns of the databases leave to run (each database's open tasks, each task once),
// as their summary lines say.
struct PreparedRun {
    int exit_code = 0;         // 3 when a campaign has tasks failed for good
    std::size_t open_dbs = 0;  // databases with tasks to run
    double checkpoint_s = 0.0; // the most demanding interval of the campaigns with work
};

PreparedRun prepareRun(std::vector<std::unique_ptr<DatabaseRun>>& dbs, const RunOptions& opt) {
    int exit_code = 0;
    std::size_t open_dbs = 0;
    double checkpoint_s = 0.0; // --checkpoint-interval is already in each campaign's value
    for (auto& d : dbs) {
        // Every campaign of the database is prepared before any is reported: a later one with a
        // larger max_attempts may retry a task an earlier one counts as failed for good.
        std::vector<std::pair<const Campaign*, PreparedCampaign>> prepared_all;
        std::vector<Campaign> campaigns = d->campaigns;
        for (Campaign& campaign : campaigns) {
            if (opt.max_attempts > 0) campaign.max_attempts = opt.max_attempts;
            if (opt.checkpoint_interval_s > 0)
                campaign.checkpoint_interval_s = opt.checkpoint_interval_s;
            prepared_all.emplace_back(&campaign, prepareCampaign(*d->store, campaign));
        }
        // Two campaigns of one database may share a task: it runs once.
        std::set<std::int64_t> seen;
        std::vector<std::size_t> added(prepared_all.size(), 0);
        for (std::size_t c = 0; c < prepared_all.size(); ++c) {
            const auto& [campaign, prepared] = prepared_all[c];
            for (const TaskRow& t : prepared.open)
                if (seen.insert(t.id).second) {
                    d->open.push_back(t);
                    ++added[c];
                }
            // The sweep checkpoints as often as the most demanding campaign with work asks.
            if (!prepared.open.empty())
                checkpoint_s = checkpoint_s > 0
                                   ? std::min(checkpoint_s, campaign->checkpoint_interval_s)
                                   : campaign->checkpoint_interval_s;
        }
        for (std::size_t c = 0; c < prepared_all.size(); ++c) {
            const auto& [campaign, prepared] = prepared_all[c];
            std::size_t retried_elsewhere = 0;
            for (std::int64_t id : prepared.failed_ids)
                retried_elsewhere += seen.count(id);
            const std::size_t failed = prepared.failed - retried_elsewhere;
            std::string notes;
            if (retried_elsewhere > 0)
                notes += ", " + std::to_string(retried_elsewhere) +
                         " of its failed tasks retried under another campaign's max_attempts";
            if (added[c] < prepared.open.size())
                notes += ", the others shared with a campaign above";
            logLine(
                stdout,
                "campaign %s: %zu tasks, %zu done, %zu failed for good, %zu to run (%zu continue "
                "from a checkpoint, %zu left running by a killed process, %zu retried)%s; "
                "database %s\n",
                campaign->name.c_str(), prepared.total, prepared.done, failed,
                prepared.open.size() + retried_elsewhere, prepared.checkpointed,
                prepared.interrupted_reset, prepared.retried + retried_elsewhere, notes.c_str(),
                d->path.c_str());
            if (prepared.unlinked > 0)
                logLine(stdout,
                        "campaign %s: %zu tasks of an earlier version of the file are no longer in "
                        "it (their results stay in the database, outside this campaign)\n",
                        campaign->name.c_str(), prepared.unlinked);
            if (failed > 0) exit_code = 3;
        }
        open_dbs += d->open.empty() ? 0 : 1;
    }
    return {exit_code, open_dbs, checkpoint_s};
}

// Runs the targets' campaigns, all databases' open tasks in one sweep; returns the exit code.
int runTargets(const RunOptions& opt, bool resume, const SweepFunction& sweep) {
    std::vector<std::unique_ptr<DatabaseRun>> dbs = collectDatabases(opt, resume);
    lockAndOpen(dbs);
    auto [exit_code, open_dbs, checkpoint_s] = prepareRun(dbs, opt);
    if (open_dbs == 0) {
        // Nothing to run, and exit 3: say why, so the code is not a puzzle.
        if (exit_code == 3)
            logLine(stdout, "nothing to run: the tasks left have failed for good (their errors: "
                            "jamsweep status); --max-attempts N retries them\n");
        return exit_code;
    }

    ProcessInfo info;
    info.host = hostName();
    info.code_version = JAMSWEEP_VERSION;
    info.pid = static_cast<std::int64_t>(getpid());
    // Under MPI without --threads each worker rank uses its own node's cores: 0 says so until the
    // workers' hellos give the job's task slots (slots_known below).
    info.threads = opt.threads > 0 ? opt.threads
                   : opt.mpi       ? 0
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    info.command = opt.command;
    info.machine = machineDescription();
    const std::atomic<bool>& stop = installStopHandlers();
    // Under mpirun the ranks' output is forwarded (through a pty by Open MPI), never a terminal a
    // live line belongs on: MPI runs always write log lines.
    Progress progress(stdout, isatty(STDOUT_FILENO) != 0 && !opt.mpi, opt.log_interval_s);
    std::vector<SweepSource> sources;
    for (auto& d : dbs) {
        if (d->open.empty()) continue;
        // Recorded only where there is work, so a refused or empty run writes no row; closed as
        // failed if an error unwinds past it.
        d->process.emplace(*d->store, info);
        SweepSource src;
        src.store = d->store.get();
        src.tasks = std::move(d->open);
        if (open_dbs > 1) src.label = d->path.stem().string();
        sources.push_back(std::move(src));
    }
    SweepOptions so;
    so.threads = opt.threads;
    so.order = parseTaskOrder(opt.order);
    so.checkpoint_interval_s = checkpoint_s;
    so.host = hostName();
    so.code_version = JAMSWEEP_VERSION;
    so.stop = &stop;
    so.progress = &progress;
    so.heartbeat = [&dbs] {
        for (auto& d : dbs)
            if (d->process) d->process->beat();
    };
    // Under MPI the row starts with the --threads of a worker (or 0): the job's slots replace it.
    if (opt.mpi)
        so.slots_known = [&dbs](int slots) {
            for (auto& d : dbs)
                if (d->process) d->process->setThreads(slots);
        };
    const SweepReport r = sweep(std::move(sources), so);
    logLine(stdout, "sweep efficiency %.3f (busy %.1f core-s / (%d %s x %.1f s wall))\n",
            r.efficiency(), r.busy_s, r.threads, opt.mpi ? "worker threads" : "threads", r.wall_s);
    // Busy is wall time; what the threads got of the cores shows when they are shared.
    if (r.busy_s > 0.0)
        logLine(stdout, "CPU share %.3f (the task threads got %.1f CPU-s of %.1f busy s)\n",
                r.cpuShare(), r.cpu_s, r.busy_s);
    if (r.failed > 0) {
        std::string paths;
        for (auto& d : dbs)
            if (d->process) paths += " " + shellWord(d->path.string());
        logLine(stdout, "%d tasks failed; their errors are in the database (jamsweep status%s)\n",
                r.failed, paths.c_str());
        exit_code = 3;
    }
    // A job that lost workers ends with their tasks left open and a non-zero exit: failed.
    const ProcessOutcome outcome = stop.load()          ? ProcessOutcome::Interrupted
                                   : r.lost_workers > 0 ? ProcessOutcome::Failed
                                                        : ProcessOutcome::Finished;
    for (auto& d : dbs)
        if (d->process) d->process->finish(outcome);
    if (stop.load()) {
        logLine(stdout, "interrupted: %d running task%s checkpointed. Resume with: %s%s\n",
                r.interrupted, r.interrupted == 1 ? "" : "s", resumeHint(opt).c_str(),
                opt.mpi ? " (or the same mpirun/srun command, or sbatch script, again)" : "");
        return 128 + (stopSignal() ? stopSignal() : 2);
    }
    return exit_code;
}

#ifdef JAMSWEEP_HAVE_MPI
// Rank 0 runs the campaigns as without MPI, with the farm as its sweep; the other ranks serve it.
int runUnderMpi(const RunOptions& opt, bool resume) {
    MpiSession session;
    const std::atomic<bool>& stop = installStopHandlers();
    FarmOptions fo;
    fo.threads = opt.threads;
    fo.heartbeat_timeout_s = opt.heartbeat_timeout_s;
    // Every rank parses the same command line, so workers beat well within rank 0's timeout.
    fo.heartbeat_interval_s = std::min(5.0, opt.heartbeat_timeout_s / 4);
    fo.host = hostName();
    fo.code_version = JAMSWEEP_VERSION;
    fo.stop = &stop;
    fo.on_lost = [](const LostWorker& w, double silent_s) {
        std::fprintf(stderr,
                     "jamsweep: rank %d (%s) has not answered for %.0f s: its %d task%s go%s "
                     "back to pending for a later run\n",
                     w.rank, w.host.empty() ? "no hello" : w.host.c_str(), silent_s, w.tasks,
                     w.tasks == 1 ? "" : "s", w.tasks == 1 ? "es" : "");
    };
    if (session.rank() != 0) {
        std::fprintf(stderr, "jamsweep: rank %d of %d on %s (pid %d): worker\n", session.rank(),
                     session.size(), fo.host.c_str(), static_cast<int>(getpid()));
        try {
            serveFarm(fo);
        } catch (const Error& e) {
            // This rank cannot go on, and rank 0 would wait for it: end the job.
            std::fprintf(stderr, "jamsweep: error on rank %d: %s\n", session.rank(), e.what());
            session.abortJob(e.exitCode());
        }
        return stopSignal() ? 128 + stopSignal() : 0;
    }
    std::fprintf(stderr, "jamsweep: rank 0 of %d on %s (pid %d): coordinator\n", session.size(),
                 fo.host.c_str(), static_cast<int>(getpid()));
    FarmCoordinator farm(session.size(), fo);
    RunOptions rank0 = opt;
    rank0.command += " (" + std::to_string(session.size()) + " ranks)";
    // Every database's open tasks in one farm run, as in one sweep on threads.
    const int code = runTargets(rank0, resume,
                                [&farm](std::vector<SweepSource> sources, const SweepOptions& so) {
                                    SweepReport r = farm.run(std::move(sources), so);
                                    r.lost_workers = static_cast<int>(farm.lostWorkers().size());
                                    return r;
                                });
    farm.shutdown();
    if (!farm.lostWorkers().empty()) {
        // A worker that stopped answering may never reach MPI_Finalize; everything is recorded,
        // so end the job rather than wait for it.
        const std::size_t lost = farm.lostWorkers().size();
        logLine(stdout,
                "%zu worker%s stopped answering; %s tasks are pending. Rerun the same command "
                "to finish them.\n",
                lost, lost == 1 ? "" : "s", lost == 1 ? "its" : "their");
        std::fflush(stdout);
        session.abortJob(code != 0 ? code : 3);
    }
    return code;
}
#else
int runUnderMpi(const RunOptions&, bool) {
    throwInvalid("--mpi: this jamsweep was built without MPI (install libopenmpi-dev and "
                 "reconfigure with -DJAMSWEEP_MPI=ON)");
}
#endif

} // namespace

void addRunCommands(CLI::App& app, int& exit_code) {
    auto opt = std::make_shared<RunOptions>();
    for (const char* name : {"run", "resume"}) {
        const bool resume = std::string(name) == "resume";
        CLI::App* cmd = app.add_subcommand(
            name, resume ? "Continue a campaign (file) or every campaign of a database"
                         : "Run a campaign file, continuing it if it has started");
        cmd->add_option(resume ? "targets" : "files", opt->targets,
                        resume ? "Campaign files (.toml) or databases: their open tasks run "
                                 "together, --threads at a time in all"
                               : "Campaign files (.toml): their open tasks run together, "
                                 "--threads at a time in all, in --order across all of them")
            ->required();
        cmd->add_option("--db", opt->db,
                        "Results database (default: <campaign name>.sqlite beside the file)");
        cmd->add_option("--threads", opt->threads, "Worker threads (default: all cores)")
            ->check(positiveInteger());
        cmd->add_option("--order", opt->order,
                        "Which open tasks start first: longest-first (the sweep ends soonest) or "
                        "shortest-first (every cheap state point done early, for campaigns that "
                        "span sessions)")
            ->check(CLI::IsMember({"longest-first", "shortest-first"}))
            ->capture_default_str();
        cmd->add_option("--max-attempts", opt->max_attempts,
                        "Attempts per task (overrides run.max_attempts)")
            ->check(positiveInteger());
        cmd->add_option("--checkpoint-interval", opt->checkpoint_interval_s,
                        "Seconds between checkpoints (overrides run.checkpoint_interval_s)")
            ->check(positiveNumber());
        cmd->add_option("--log-interval", opt->log_interval_s,
                        "Seconds between progress lines when the output is not a terminal")
            ->check(positiveNumber())
            ->capture_default_str();
        cmd->add_flag("--mpi", opt->mpi,
                      "Run across the ranks of mpirun/srun: rank 0 keeps the database, the others "
                      "run tasks with --threads each (docs/cluster.md)");
        CLI::Option* mpi_flag = cmd->get_option("--mpi");
        cmd->add_option("--heartbeat-timeout", opt->heartbeat_timeout_s,
                        "With --mpi: seconds of silence after which a worker's tasks go back to "
                        "pending (default 120)")
            ->check(positiveNumber())
            ->needs(mpi_flag);
        cmd->callback([opt, &exit_code, resume, name]() {
            // Started by mpirun or srun with several ranks but without --mpi, every rank would
            // run the campaign on its own and all but one would fail on the database's lock
            // (and mpirun would then end the one that runs): say so before anything starts.
            if (!opt->mpi)
                if (const auto launched = launcherRank(); launched && launched->size > 1)
                    throwInvalid("started as one of " + std::to_string(launched->size) +
                                 " MPI ranks (" + launched->variable +
                                 ") without --mpi: add --mpi, or run it without mpirun/srun");
            opt->command = commandLine();
            if (opt->command.empty()) // no /proc: the options that decide what runs
                opt->command =
                    std::string(name) + " " + joinTargets(opt->targets) +
                    (opt->db.empty() ? "" : " --db " + opt->db) +
                    (opt->threads > 0 ? " --threads " + std::to_string(opt->threads) : "") +
                    " --order " + opt->order + (opt->mpi ? " --mpi" : "");
            exit_code =
                opt->mpi ? runUnderMpi(*opt, resume)
                         : runTargets(*opt, resume,
                                      [](std::vector<SweepSource> sources, const SweepOptions& so) {
                                          return runSweep(std::move(sources), so);
                                      });
        });
    }
}

} // namespace jamsweep::cli
