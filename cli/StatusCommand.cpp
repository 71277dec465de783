#include "cli/StatusCommand.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "cli/DatabaseArgument.hpp"
#include "cli/MachineDescription.hpp"
#include "cli/NumberValidators.hpp"
#include "cli/ShellWord.hpp"
#include "store/ProcessLock.hpp"
#include "store/ProcessLog.hpp"
#include "store/ResultReader.hpp"
#include "store/ResultStore.hpp"
#include "store/RunFile.hpp"
#include "store/TaskQueries.hpp"
#include "store/UtcTime.hpp"
#include "sweep/Campaign.hpp"
#include "sweep/CampaignRun.hpp"
#include "sweep/CheckpointHeld.hpp"
#include "sweep/Progress.hpp"

namespace jamsweep::cli {

namespace {

// The ETA's rate: particle-steps per CPU-second of each law, over the kRateTasks most recently
// finished tasks of that law in all the databases given, on the machine running the campaigns
// (rateMachine) once it has run at least kRateTasksHere of them whole (the rate of another machine
// can differ several-fold: 7e6 on a Xeon against 2.8e7 on an EPYC for the same tasks), else on any.
// CPU time, unlike wall time, leaves out the time a task waited for a core.
constexpr int kRateTasks = 20;
constexpr int kRateTasksHere = 2;

// Particle-steps done in `seconds` (CPU or wall) by `tasks` finished tasks; for a CPU rate,
// whether they ran on this machine, and how many of the law's did when too few for that.
struct LawRate {
    double cost = 0.0, seconds = 0.0;
    int tasks = 0;
    bool here = false;
    int tasks_here = 0;
};

std::map<std::string, LawRate> sumRates(std::vector<FinishedTaskTime> all) {
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& a, const auto& b) { return a.finished_at > b.finished_at; });
    std::map<std::string, LawRate> rates;
    for (const FinishedTaskTime& t : all) {
        LawRate& r = rates[t.law];
        if (r.tasks == kRateTasks) continue;
        r.cost += t.cost, r.seconds += t.cpu_s, ++r.tasks;
    }
    return rates;
}

// The machine whose rate the ETA takes: that of a process running the campaigns now (open, its
// heartbeat within 5 minutes, not under MPI, whose row names only rank 0's machine), else this
// one's (`status` may run on another host than the campaigns: a login node, say).
struct RateMachine {
    std::string machine;
    const char* label = "this machine";
    int threads = 0; // of the processes running them now (each once); 0 when none is
};

RateMachine rateMachine(std::vector<ResultStore>& stores) {
    RateMachine r;
    std::string seen;
    // One process running several databases has a row in each: its threads count once.
    std::set<std::tuple<std::string, std::int64_t, std::string>> live;
    const std::optional<std::int64_t> now = parseUtc(utcNow());
    for (ResultStore& store : stores) {
        if (store.schemaVersion() < 4) continue;
        for (const ProcessEntry& p : listProcesses(store)) {
            const std::optional<std::int64_t> beat = parseUtc(p.last_seen_at);
            if (p.ended_at || !beat || !now || *now - *beat > 300) continue;
            // An MPI job's row holds its task slots (once its workers said hello), but names only
            // rank 0's machine: its threads count, its machine does not set the rate.
            if (live.emplace(p.host, p.pid, p.started_at).second) r.threads += p.threads;
            if (!p.machine || p.machine->empty() || p.command.find("--mpi") != std::string::npos)
                continue;
            if (p.last_seen_at > seen) seen = p.last_seen_at, r.machine = *p.machine;
        }
    }
    if (!r.machine.empty()) {
        r.label = "the machine running them now";
        return r;
    }
    r.machine = machineDescription();
    return r;
}

std::map<std::string, LawRate> lawRates(std::vector<ResultStore>& stores,
                                        const std::string& machine) {
    std::vector<FinishedTaskTime> any, here;
    for (ResultStore& store : stores) {
        const std::vector<FinishedTaskTime> recent = store.recentFinishedTaskTimes(kRateTasks);
        any.insert(any.end(), recent.begin(), recent.end());
        if (machine.empty()) continue;
        const std::vector<FinishedTaskTime> mine =
            store.recentFinishedTaskTimes(kRateTasks, machine);
        here.insert(here.end(), mine.begin(), mine.end());
    }
    std::map<std::string, LawRate> rates = sumRates(std::move(any));
    for (auto& [law, r] : sumRates(std::move(here))) {
        if (r.tasks >= kRateTasksHere) {
            r.here = true;
            rates[law] = r;
        } else {
            rates[law].tasks_here = r.tasks;
        }
    }
    return rates;
}

// Seconds to run `remaining_cost` on `cores`: at its law's CPU-time rate, else (marked `wall`)
// at the wall-time rate of the finished tasks of its law in the databases given, too long if
// they shared their cores. The CPU rate reads the tasks table (a task in no campaign any more
// counts); the wall rate the campaigns' rows (a task two campaigns share counts twice). A task
// runs on one core, so the largest task left (`largest_cost`) takes its own time however many
// cores there are: the ETA is the longer of the two, and `lone` is that task's time alone.
struct Eta {
    std::optional<double> seconds;
    bool wall = false;
    double shared = 0.0, lone = 0.0; // the work over all the cores; the largest task alone
};

Eta eta(const CampaignStatus& s, double largest_cost,
        const std::map<std::string, LawRate>& cpu_rates,
        const std::map<std::string, LawRate>& wall_rates, int cores) {
    if (s.remaining_cost <= 0) return {0.0, false};
    for (const auto* rates : {&cpu_rates, &wall_rates}) {
        const auto it = rates->find(s.law);
        if (it != rates->end() && it->second.seconds > 0 && it->second.cost > 0) {
            const double rate = it->second.cost / it->second.seconds;
            const double shared = s.remaining_cost / rate / cores, lone = largest_cost / rate;
            return {std::max(shared, lone), rates == &wall_rates, shared, lone};
        }
    }
    return {};
}

std::string etaText(double open, const Eta& e) {
    if (open == 0) return "-";
    if (!e.seconds) return "?";
    return formatDuration(*e.seconds) + (e.wall ? "*" : "");
}

std::string particleSteps(double cost) {
    if (cost <= 0) return "0";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2e", cost);
    return buf;
}

// retry: failed tasks the next run retries, open work like the pending ones.
void printRow(const std::string& name, const CampaignStatus& s, const Eta& e, std::int64_t retry) {
    std::printf("%-24s %8lld %8lld %8lld %8lld %14s %12s\n", name.c_str(),
                static_cast<long long>(s.pending), static_cast<long long>(s.running),
                static_cast<long long>(s.done), static_cast<long long>(s.failed),
                particleSteps(s.remaining_cost).c_str(),
                etaText(static_cast<double>(s.pending + s.running + retry), e).c_str());
}

// The failed tasks of a campaign that its next run would retry (attempts below the file's
// max_attempts; a run's --max-attempts can change that): their count and expected cost. None if
// the stored text does not parse (a newer file format, say).
RetriableFailures retriable(ResultStore& store, const StoredCampaign& c) {
    int max_attempts = 0;
    try {
        max_attempts = parseCampaign(c.text, c.name).max_attempts;
    } catch (const Error&) {
        return {};
    }
    return retriableFailures(store, c.id, max_attempts);
}

// The particle-steps that the checkpoints of a campaign's unfinished tasks already hold, which a
// resumed run does not redo, the tasks that have one, and the particle-steps left of the largest
// unfinished task. A run file that cannot be read, or that belongs to another task, counts as no
// progress.
struct OpenWork {
    std::vector<std::int64_t> checkpointed;
    double checkpointed_steps = 0.0;
    double largest_left = 0.0;
};

OpenWork openWork(ResultStore& store, const StoredCampaign& c) {
    OpenWork w;
    for (const TaskRow& t : store.campaignTasks(c.id)) {
        if (t.status != TaskStatus::Pending && t.status != TaskStatus::Running) continue;
        const double held = checkpointHeld(store.runsDirectory(), t);
        if (held > 0.0) w.checkpointed.push_back(t.id);
        w.checkpointed_steps += held;
        w.largest_left = std::max(w.largest_left, t.spec.cost - held);
    }
    return w;
}

// The reruns of `fill-correlations --rerun` that wait in <run file>.rerun (stopped, to be
// continued by the same command) or are running now (the database's rerun lock is held).
void printReruns(ResultStore& store) {
    const std::filesystem::path runs = store.runsDirectory();
    std::error_code ec;
    std::vector<std::string> files;
    for (std::filesystem::directory_iterator it(runs, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().extension() == ".rerun") files.push_back(it->path().stem().string());
    if (files.empty()) return;
    std::sort(files.begin(), files.end());
    const bool running = ProcessLock::isHeld(store.path().string() + ".rerun");
    std::printf("%s: %zu rerun%s of fill-correlations --rerun %s, %s in %s/*.rerun:\n",
                store.path().string().c_str(), files.size(), files.size() == 1 ? "" : "s",
                running ? "running now" : "stopped (the same command continues them)",
                files.size() == 1 ? "its checkpoint" : "their checkpoints", runs.string().c_str());
    for (const std::string& file : files) {
        if (const std::optional<RunFileTask> task = taskOfRunFile(store, file, "Pi*")) {
            // How far it is: its checkpoint's step against the task's steps (cost / N). A file
            // being written that cannot be read now says nothing.
            std::string done;
            try {
                const RunFileProgress p = RunFile::readProgress(runs / (file + ".rerun"));
                const double steps = task->cost / static_cast<double>(task->n);
                if (p.task_key == task->key && p.checkpoint_step && steps > 0) {
                    char buf[96];
                    std::snprintf(buf, sizeof buf, ", checkpoint at step %.3g of %.3g (%.0f%%)",
                                  static_cast<double>(*p.checkpoint_step), steps,
                                  100.0 * static_cast<double>(*p.checkpoint_step) / steps);
                    done = buf;
                }
            } catch (const Error&) {
            }
            const TaskPoint& t = task->point;
            std::printf("  %s %s=%.6g Gamma=%.6g seed=%lld%s\n", t.law.c_str(), t.label.c_str(),
                        t.value, t.gamma, static_cast<long long>(t.seed), done.c_str());
        } else
            std::printf("  %s (no task of this database)\n", file.c_str());
    }
}

void printFailures(ResultStore& store) {
    bool header = false;
    for (const FailedTask& f : failedTasks(store, 10, "Pi")) {
        if (!header)
            std::printf("\nfailed tasks in %s:\n", store.path().string().c_str()), header = true;
        const TaskPoint& t = f.point;
        std::printf("  %s %s=%.6g Gamma=%.3g seed=%lld: %s\n", t.law.c_str(), t.label.c_str(),
                    t.value, t.gamma, static_cast<long long>(t.seed), f.error.c_str());
    }
}

// One line on the processes that ran a database's campaigns; their entries go into `all`.
void printProcesses(ResultStore& store, std::vector<ProcessEntry>& all) {
    const std::string db = store.path().string();
    if (store.schemaVersion() < 3) {
        std::printf("%s: no process record (schema version %lld; kept from version 3 on)\n",
                    db.c_str(), static_cast<long long>(store.schemaVersion()));
        return;
    }
    const std::vector<ProcessEntry> processes = listProcesses(store);
    if (processes.empty()) {
        // Finished tasks without a process: run before the database recorded processes (an older
        // build), or copied in from another database.
        const std::int64_t done = doneTaskCount(store);
        if (done == 0)
            std::printf("%s: no process has run it\n", db.c_str());
        else
            std::printf("%s: no process recorded (its %lld finished task%s ran before it "
                        "recorded processes, or came from another database)\n",
                        db.c_str(), static_cast<long long>(done), done == 1 ? "" : "s");
        return;
    }
    std::vector<std::string> hosts;
    int open = 0, killed = 0;
    std::string last = processes.front().last_seen_at;
    for (const ProcessEntry& p : processes) {
        // The host name, and the machine where the process recorded it (schema 4).
        const std::string where = p.machine ? p.host + " (" + *p.machine + ")" : p.host;
        if (std::find(hosts.begin(), hosts.end(), where) == hosts.end()) hosts.push_back(where);
        open += p.ended_at ? 0 : 1;
        killed += p.ended_at && !p.outcome ? 1 : 0;
        last = std::max(last, p.ended_at ? *p.ended_at : p.last_seen_at);
    }
    std::string host_list;
    for (const std::string& h : hosts)
        host_list += (host_list.empty() ? "" : ", ") + h;
    std::printf("%s: %zu process%s (%d killed, %d open: running, or killed since the last run) on "
                "%s, %s to %s, "
                "wall time %s\n",
                db.c_str(), processes.size(), processes.size() == 1 ? "" : "es", killed, open,
                host_list.c_str(), processes.front().started_at.c_str(), last.c_str(),
                formatDuration(wallTimeSeconds(processes)).c_str());
    all.insert(all.end(), processes.begin(), processes.end());
}

// What `run FILE` would change in a campaign's database: a file never run, or one edited since
// the database took its text (status otherwise counts the stored tasks only, and an edit would go
// unseen until the next run). Nothing when the file is the text run.
void printFileChanges(const Campaign& c, const std::filesystem::path& db) {
    const std::vector<TaskSpec> specs = campaignTaskSpecs(c); // validates the grid, too
    double all = 0.0;
    for (const TaskSpec& t : specs)
        all += t.cost;
    std::error_code ec;
    const std::string db_option =
        db == defaultDatabasePath(c) ? std::string() : " --db " + shellWord(db.string());
    if (!std::filesystem::exists(db, ec)) {
        std::printf("%s: not run yet (no %s): %zu tasks, %s particle-steps; `jamsweep run %s%s` "
                    "starts it\n",
                    c.path.c_str(), db.c_str(), specs.size(), particleSteps(all).c_str(),
                    shellWord(c.path.string()).c_str(), db_option.c_str());
        return;
    }
    ResultStore store = ResultStore::openForReading(db);
    for (const StoredCampaign& stored : store.campaigns()) {
        if (stored.name != c.name) continue;
        if (stored.text == c.text) return;
        std::set<std::string> have;
        for (const TaskRow& row : store.campaignTasks(stored.id))
            have.insert(row.spec.key);
        // A task new to this campaign that the database holds done (another campaign's, or one
        // an earlier edit of this one dropped) is only linked by the run: it costs nothing.
        const std::set<std::string> done = doneTaskKeys(store);
        std::size_t added = 0, linked = 0;
        double to_run = 0.0;
        std::set<std::string> keys;
        for (const TaskSpec& t : specs) {
            keys.insert(t.key);
            if (have.count(t.key)) continue;
            ++added;
            if (done.count(t.key))
                ++linked;
            else
                to_run += t.cost;
        }
        std::size_t dropped = 0;
        for (const std::string& k : have)
            dropped += keys.count(k) ? 0 : 1;
        if (added == 0 && dropped == 0)
            std::printf("%s differs from the text campaign %s was run with, with the same tasks "
                        "(the next run stores the new text)\n",
                        c.path.c_str(), c.name.c_str());
        else
            std::printf("%s differs from the text campaign %s was run with: `jamsweep run` adds "
                        "%zu task%s (%s particle-steps, not counted above%s) and drops %zu from "
                        "the campaign (their results kept)\n",
                        c.path.c_str(), c.name.c_str(), added, added == 1 ? "" : "s",
                        particleSteps(to_run).c_str(),
                        linked == 0
                            ? ""
                            : ("; " + std::to_string(linked) +
                               " of them done already in the database, which the run only links: " +
                               "another campaign's, or dropped by an earlier edit")
                                  .c_str(),
                        dropped);
        return;
    }
    std::printf("%s: campaign %s is not in %s yet: %zu tasks, %s particle-steps; `jamsweep run "
                "%s%s` adds it\n",
                c.path.c_str(), c.name.c_str(), db.c_str(), specs.size(),
                particleSteps(all).c_str(), shellWord(c.path.string()).c_str(), db_option.c_str());
}

// The databases status reads and the campaign files it describes. --db is the database of the
// campaign files given (as for query), and not given with a database named directly. A campaign
// file whose database does not exist yet is not an error: it is described (its tasks and cost)
// after the table, as an edited one is.
struct StatusTargets {
    std::vector<std::filesystem::path> databases;
    std::vector<std::pair<Campaign, std::filesystem::path>> files;
};

StatusTargets statusTargets(const std::vector<std::string>& targets, const std::string& db) {
    std::vector<std::filesystem::path> paths;
    std::vector<std::pair<Campaign, std::filesystem::path>> files;
    std::error_code ec;
    std::set<std::filesystem::path> seen_files;
    for (const std::string& t : targets) {
        if (!isCampaignFile(t)) {
            if (!db.empty() && std::filesystem::weakly_canonical(t, ec) !=
                                   std::filesystem::weakly_canonical(db, ec))
                throwInvalid("db: give the database as the target or with --db, not both (" + t +
                             " and " + db + "; --db is the database of the campaign files given)");
            paths.push_back(resolveDatabase(t, ""));
            continue;
        }
        Campaign c = loadCampaign(t);
        if (!seen_files.insert(std::filesystem::weakly_canonical(c.path, ec)).second)
            continue; // named twice
        const std::filesystem::path where =
            db.empty() ? defaultDatabasePath(c) : std::filesystem::path(db);
        if (db.empty() && std::filesystem::exists(where, ec)) paths.push_back(where);
        files.emplace_back(std::move(c), where);
    }
    // --db: the campaign files' database, described as not run yet when it is missing; with no
    // campaign file a missing one is refused by the open, naming it.
    if (!db.empty() && (files.empty() || std::filesystem::exists(db, ec)))
        paths.insert(paths.begin(), db);
    if (paths.empty() && files.empty())
        paths.push_back(resolveDatabase("", "")); // throws: names what to give
    return {distinctDatabases(paths), std::move(files)};
}

// A campaign's row: its counts (the particle-steps left less what checkpoints hold, plus the
// failed tasks its next run retries), those retries, and its largest unfinished task.
struct Row {
    CampaignStatus s;
    std::int64_t retry = 0;
    double largest_left = 0.0; // particle-steps
};

struct StatusRows {
    std::vector<Row> rows;
    std::map<std::string, LawRate> wall_rates; // the finished tasks' wall-time rate per law
    // unfinished tasks whose checkpoints hold some of their work (one in two campaigns once)
    std::set<std::pair<std::string, std::int64_t>> partial;
};

StatusRows statusRows(std::vector<ResultStore>& stores) {
    StatusRows out;
    for (ResultStore& store : stores) {
        const std::vector<StoredCampaign> stored = store.campaigns();
        for (CampaignStatus s : store.status()) {
            std::int64_t retry = 0;
            double largest_left = 0.0;
            for (const StoredCampaign& c : stored)
                if (c.name == s.name) {
                    const RetriableFailures again = retriable(store, c);
                    s.remaining_cost += again.cost;
                    retry = again.count;
                    const OpenWork open = openWork(store, c);
                    s.remaining_cost = std::max(0.0, s.remaining_cost - open.checkpointed_steps);
                    largest_left = std::max(open.largest_left, again.largest);
                    for (std::int64_t id : open.checkpointed)
                        out.partial.insert({store.path().string(), id});
                }
            LawRate& w = out.wall_rates[s.law];
            w.cost += s.done_cost, w.seconds += s.done_wall_s, w.tasks += s.done;
            out.rows.push_back({s, retry, largest_left});
        }
    }
    return out;
}

// The note under the table: what "left" counts and what the ETA assumes, with the rates it used.
void printTableNote(std::int64_t total_retry, std::size_t partial, int cores,
                    const char* cores_from, const RateMachine& where,
                    const std::map<std::string, LawRate>& rates, bool any_wall) {
    const std::string& machine = where.machine;
    std::string measured;
    for (const auto& [law, r] : rates) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s%s %.3g (%d task%s%s)", measured.empty() ? "" : ", ",
                      law.c_str(), r.cost / r.seconds, r.tasks, r.tasks == 1 ? "" : "s",
                      r.here            ? " on it"
                      : machine.empty() ? ""
                                        : (", on any machine: " + std::to_string(r.tasks_here) +
                                           " ran whole on this one")
                                              .c_str());
        measured += buf;
    }
    const std::string from_checkpoints =
        partial > 0 ? ", less what the checkpoints of " + std::to_string(partial) + " of them hold"
                    : ", counted whole (none has a checkpoint)";
    std::printf(
        "(left: the expected particle-steps of the pending and running tasks%s%s; ETA: on %d "
        "core%s (%s), one task a core, at the particle-steps per CPU-second of the last %d "
        "finished tasks of each law, on %s (%s) once it has run %d whole%s%s)\n",
        total_retry > 0 ? (" and of the " + std::to_string(total_retry) +
                           " failed ones the next run retries (attempts below max_attempts)")
                              .c_str()
                        : "",
        from_checkpoints.c_str(), cores, cores == 1 ? "" : "s", cores_from, kRateTasks, where.label,
        machine.empty() ? "unknown" : machine.c_str(), kRateTasksHere,
        measured.empty() ? " (no finished task has a CPU time yet: one recorded from schema 5 "
                           "on, and kept over a killed process from build 40c5ffa on)"
                         : (": " + measured).c_str(),
        any_wall ? "; * at the wall-time rate of the finished tasks of the law, too long if "
                   "they shared their cores"
                 : "");
}

} // namespace

void addStatusCommand(CLI::App& app) {
    auto targets = std::make_shared<std::vector<std::string>>();
    auto db = std::make_shared<std::string>();
    auto threads = std::make_shared<int>(0);
    CLI::App* cmd = app.add_subcommand(
        "status", "Task counts per campaign, the particle-steps left and the ETA");
    cmd->add_option("targets", *targets,
                    "Campaign files (.toml) or databases; more than one campaign gets a total row");
    cmd->add_option("--db", *db, "Results database of the campaign files given");
    cmd->add_option("--threads", *threads,
                    "Cores the ETA assumes (default: the --threads of the process running the "
                    "campaigns now, else all of this machine's)")
        ->check(positiveInteger());
    cmd->callback([targets, db, threads]() {
        auto [paths, files] = statusTargets(*targets, *db);
        // Open them all first, so a bad one is refused before anything is printed.
        std::vector<ResultStore> stores;
        for (const std::filesystem::path& path : paths)
            stores.push_back(ResultStore::openForReading(path));
        if (stores.empty()) { // campaign files never run: nothing stored to count
            for (const auto& [c, where] : files)
                printFileChanges(c, where);
            return;
        }
        const RateMachine where = rateMachine(stores);
        const std::string& machine = where.machine;
        // The cores the ETA assumes: --threads, else those of the process running the campaigns
        // now (its --threads), else all of this machine's.
        const int cores = *threads > 0        ? *threads
                          : where.threads > 0 ? where.threads
                                              : std::max(1u, std::thread::hardware_concurrency());
        const char* cores_from = *threads > 0        ? "--threads"
                                 : where.threads > 0 ? "the threads of the processes running them"
                                                     : "this machine's";
        const std::map<std::string, LawRate> rates = lawRates(stores, machine);
        // Every campaign first (the fallback rate pools the finished tasks of each law).
        const StatusRows read = statusRows(stores);
        CampaignStatus total;
        Eta total_eta{0.0, false};
        std::int64_t total_retry = 0;
        const std::size_t rows = read.rows.size();
        bool any_wall = false;
        // After the table's data is read: a task table damaged past its header fails before any
        // output (the process and error lists below are read as they are printed).
        std::printf("%-24s %8s %8s %8s %8s %14s %12s\n", "campaign", "pending", "running", "done",
                    "failed", "left (p-steps)", "ETA");
        double longest_lone = 0.0; // the longest single task left, on its own core
        double shared = 0.0;       // every campaign's work one after another on all the cores
        for (const auto& [s, retry, largest_left] : read.rows) {
            const Eta e = eta(s, largest_left, rates, read.wall_rates, cores);
            printRow(s.name, s, e, retry);
            // The total: the campaigns' work shares the cores (one process runs them together),
            // but no sooner than the longest task left alone.
            if (total_eta.seconds && e.seconds) {
                shared += e.shared, longest_lone = std::max(longest_lone, e.lone);
                total_eta.seconds = std::max(shared, longest_lone);
            } else {
                total_eta.seconds.reset();
            }
            const bool open = s.pending + s.running + retry > 0;
            total_eta.wall = total_eta.wall || (e.wall && open);
            any_wall = any_wall || (e.wall && open);
            total_retry += retry;
            total.pending += s.pending, total.running += s.running, total.done += s.done;
            total.failed += s.failed, total.remaining_cost += s.remaining_cost;
        }
        if (rows > 1) printRow("total", total, total_eta, total_retry);
        printTableNote(total_retry, read.partial.size(), cores, cores_from, where, rates, any_wall);
        // Wall time: the union of the processes' times (one that was killed counts to its last
        // heartbeat), so campaigns that ran side by side count once.
        std::vector<ProcessEntry> all;
        std::size_t recorded = 0;
        for (ResultStore& store : stores) {
            const std::size_t before = all.size();
            printProcesses(store, all);
            recorded += all.size() > before ? 1 : 0;
        }
        if (recorded > 1)
            std::printf(
                "all: wall time %s (the processes recorded in %zu of the %zu databases, side "
                "by side counted once)\n",
                formatDuration(wallTimeSeconds(all)).c_str(), recorded, stores.size());
        for (ResultStore& store : stores)
            printReruns(store);
        for (ResultStore& store : stores)
            printFailures(store);
        for (const auto& [c, where] : files)
            printFileChanges(c, where);
    });
}

} // namespace jamsweep::cli
