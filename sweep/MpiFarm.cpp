#include "sweep/MpiFarm.hpp"

#include <mpi.h>
#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <list>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "engine/Error.hpp"
#include "sweep/FarmMessage.hpp"
#include "sweep/TaskRunner.hpp"

namespace jamsweep {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// Polling with a short sleep: Open MPI's blocking receive spins a core, which a coordinator that
// shares a node with a worker cannot afford.
void pause() {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

// Non-blocking sends, each buffer kept until MPI is done with it, so that no rank ever blocks on
// a peer that is itself sending.
class Outbox {
public:
    void post(int dest, FarmTag tag, FarmBytes bytes = {}) {
        Pending& p = m_pending.emplace_back();
        p.bytes = std::move(bytes);
        MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, dest,
                  static_cast<int>(tag), MPI_COMM_WORLD, &p.request);
    }
    void progress() {
        for (auto it = m_pending.begin(); it != m_pending.end();) {
            int done = 0;
            MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
            it = done ? m_pending.erase(it) : std::next(it);
        }
    }
    // Waits for the sends to complete, at most timeout_s (a peer may be gone).
    void flush(double timeout_s) {
        const auto t0 = Clock::now();
        for (progress(); !m_pending.empty() && secondsSince(t0) < timeout_s; progress())
            pause();
    }

private:
    struct Pending {
        FarmBytes bytes;
        MPI_Request request = MPI_REQUEST_NULL;
    };
    std::list<Pending> m_pending; // a list: the buffers must not move
};

struct Received {
    int source = 0;
    FarmTag tag = FarmTag::Stop;
    FarmBytes bytes;
};

std::optional<Received> tryReceive(int source) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    Received r;
    r.source = status.MPI_SOURCE;
    r.tag = static_cast<FarmTag>(status.MPI_TAG);
    r.bytes.resize(static_cast<std::size_t>(count));
    MPI_Recv(r.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    return r;
}

// The CPUs this process may run on: mpirun binds ranks to cores or sockets by default, and
// Slurm confines a task to its allocation; hardware_concurrency() sees neither.
int availableCpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// One database, however its path was spelled (relative, with "..", through a symlink).
std::string databaseKey(const ResultStore& store) {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::weakly_canonical(store.path(), ec);
    if (!ec) return p.string();
    const std::filesystem::path a = std::filesystem::absolute(store.path(), ec);
    return (ec ? store.path() : a).string();
}

} // namespace

// ---- rank 0 ----

struct FarmCoordinator::State {
    struct Worker {
        bool hello = false, stopping = false, lost = false;
        int slots = 0;
        HelloMessage info;
        Clock::time_point last_heard;
        std::vector<std::size_t> held; // indices into the current run's tasks
        int freeSlots() const { return slots - static_cast<int>(held.size()); }
        bool usable() const { return hello && !stopping && !lost; }
    };
    FarmOptions options;
    std::vector<Worker> workers; // index = rank; 0 unused
    std::vector<LostWorker> lost;
    // Tasks of lost workers, by database and id: never handed out again by this process (another
    // campaign of the same database may share them), since the lost worker may still be writing
    // their run files.
    // Keyed by the database's canonical path, so that another spelling of it in a later run is
    // the same database.
    std::set<std::pair<std::string, std::int64_t>> given_up;
    // The id the next task gets on the wire: unique over every run of this coordinator and every
    // database (a database's task ids are not), so that a lost worker's late outcome of an
    // earlier run is never taken for a task of this one.
    std::int64_t next_wire_id = 1;
    Outbox outbox;
    bool shut_down = false;
};

FarmCoordinator::FarmCoordinator(int ranks, const FarmOptions& options)
    : m_state(std::make_unique<State>()) {
    if (ranks < 2)
        throwInvalid("--mpi needs at least 2 ranks (rank 0 coordinates, the others run tasks)");
    m_state->options = options;
    m_state->workers.resize(static_cast<std::size_t>(ranks));
    for (auto& w : m_state->workers)
        w.last_heard = Clock::now();
}

FarmCoordinator::~FarmCoordinator() {
    shutdown();
}

void FarmCoordinator::shutdown() {
    State& s = *m_state;
    if (s.shut_down) return;
    s.shut_down = true;
    for (std::size_t r = 1; r < s.workers.size(); ++r)
        s.outbox.post(static_cast<int>(r), FarmTag::Shutdown);
    s.outbox.flush(5.0);
}

const std::vector<LostWorker>& FarmCoordinator::lostWorkers() const noexcept {
    return m_state->lost;
}

SweepReport FarmCoordinator::run(ResultStore& store, std::vector<TaskRow> tasks,
                                 const SweepOptions& opt) {
    std::vector<SweepSource> sources(1);
    sources[0].store = &store;
    sources[0].tasks = std::move(tasks);
    return run(std::move(sources), opt);
}

SweepReport FarmCoordinator::run(std::vector<SweepSource> sources, const SweepOptions& opt) {
    State& s = *m_state;
    SweepReport report;
    // All sources' tasks in one list, but those given up; source[i] says whose task i is.
    std::vector<std::filesystem::path> runs;
    for (SweepSource& k : sources) {
        runs.push_back(std::filesystem::absolute(k.store->runsDirectory()));
        const std::string db = databaseKey(*k.store);
        std::erase_if(k.tasks, [&](const TaskRow& t) { return s.given_up.count({db, t.id}) > 0; });
    }
    MergedTasks merged = mergeSources(sources, opt.order, runs);
    std::vector<TaskRow>& tasks = merged.tasks;
    const std::vector<std::size_t>& source = merged.source;
    const std::vector<std::string>& labels = merged.labels;
    auto storeOf = [&](std::size_t i) -> ResultStore& { return *sources[source[i]].store; };
    // Task i travels as wire id first_wire + i.
    const std::int64_t first_wire = s.next_wire_id;
    s.next_wire_id += static_cast<std::int64_t>(tasks.size());
    std::map<std::int64_t, std::size_t> index_of;
    for (std::size_t i = 0; i < tasks.size(); ++i)
        index_of[first_wire + static_cast<std::int64_t>(i)] = i;
    std::vector<std::atomic<double>> strain_done(tasks.size());
    for (auto& v : strain_done)
        v.store(0.0);
    const auto t0 = Clock::now();
    std::size_t next = 0;
    bool stopping = false;
    auto slots = [&] {
        int n = 0;
        for (const auto& w : s.workers)
            n += w.hello ? w.slots : 0;
        return std::max(n, 1);
    };

    auto release = [&](State::Worker& w, std::int64_t task_id) -> std::optional<std::size_t> {
        const auto it = index_of.find(task_id);
        if (it == index_of.end()) return std::nullopt;
        const auto held = std::find(w.held.begin(), w.held.end(), it->second);
        if (held != w.held.end()) w.held.erase(held);
        return it->second;
    };
    auto handle = [&](Received& m) {
        State::Worker& w = s.workers.at(static_cast<std::size_t>(m.source));
        w.last_heard = Clock::now();
        switch (m.tag) {
        case FarmTag::Hello:
            w.info = decodeHello(m.bytes);
            w.slots = std::max(1, w.info.slots);
            w.hello = !w.lost;
            break;
        case FarmTag::Heartbeat: {
            const HeartbeatMessage h = decodeHeartbeat(m.bytes);
            w.stopping = w.stopping || h.stopping;
            for (const auto& [task, strain] : h.strain_done)
                if (const auto it = index_of.find(task); it != index_of.end())
                    strain_done[it->second].store(strain);
            break;
        }
        case FarmTag::Outcome: {
            const OutcomeMessage o = decodeOutcome(m.bytes);
            const std::optional<std::size_t> i = release(w, o.task_id);
            // Not in this run: a lost worker's late outcome for an earlier campaign; the task
            // stays pending for a later run.
            if (!i) break;
            // A late outcome of a lost worker is still the task's true outcome: its run file is
            // complete, and nobody else ran the task in this run.
            recordOutcome(storeOf(*i), tasks[*i].id, o.outcome, report);
            if (o.outcome.kind == TaskOutcome::Kind::Interrupted) w.stopping = true;
            if (opt.progress) opt.progress->finished(*i, o.outcome);
            break;
        }
        default:
            throw Error(ErrorCode::Internal,
                        "farm: unexpected message from rank " + std::to_string(m.source));
        }
    };
    auto loseWorker = [&](std::size_t rank) {
        State::Worker& w = s.workers[rank];
        w.lost = true;
        s.lost.push_back({static_cast<int>(rank), w.info.host, static_cast<int>(w.held.size())});
        if (s.options.on_lost) s.options.on_lost(s.lost.back(), secondsSince(w.last_heard));
        for (std::size_t i : w.held) {
            TaskOutcome o;
            o.kind = TaskOutcome::Kind::Interrupted;
            // Not known to be checkpointed: it resumes from its last periodic checkpoint.
            o.error = "its worker stopped answering; pending again, from its last checkpoint";
            // Its time on the task is lost with it: the task's CPU time becomes unknown, until a
            // later segment resumes from a checkpoint that carries the run's CPU time.
            storeOf(i).markInterrupted(tasks[i].id, 0.0, std::nullopt);
            s.given_up.insert({databaseKey(storeOf(i)), tasks[i].id});
            ++report.interrupted;
            if (opt.progress) opt.progress->finished(i, o);
        }
        w.held.clear();
    };

    // Every worker says hello once; wait for them (or their timeout) so the first tasks spread
    // over all of them and the progress line knows the slots.
    auto waiting = [&] {
        for (std::size_t r = 1; r < s.workers.size(); ++r) {
            const State::Worker& w = s.workers[r];
            if (!w.hello && !w.lost && secondsSince(w.last_heard) <= s.options.heartbeat_timeout_s)
                return true;
        }
        return false;
    };
    while (waiting() && !(opt.stop && opt.stop->load())) {
        if (auto m = tryReceive(MPI_ANY_SOURCE))
            handle(*m);
        else
            pause();
    }
    if (opt.progress) opt.progress->begin(tasks, slots(), labels);
    if (opt.slots_known) opt.slots_known(slots());

    for (;;) {
        bool busy = false;
        if (!stopping && opt.stop && opt.stop->load()) {
            stopping = true;
            for (std::size_t r = 1; r < s.workers.size(); ++r)
                if (!s.workers[r].lost) s.outbox.post(static_cast<int>(r), FarmTag::Stop);
        }
        while (auto m = tryReceive(MPI_ANY_SOURCE)) {
            handle(*m);
            busy = true;
        }
        // Longest first, to the worker with the most free slots; none once a stop is asked for
        // (a signal that came while the messages above were handled: the next pass says so).
        while (!stopping && next < tasks.size() && !(opt.stop && opt.stop->load())) {
            State::Worker* best = nullptr;
            std::size_t best_rank = 0;
            for (std::size_t r = 1; r < s.workers.size(); ++r) {
                State::Worker& w = s.workers[r];
                if (w.usable() && w.freeSlots() > 0 && (!best || w.freeSlots() > best->freeSlots()))
                    best = &w, best_rank = r;
            }
            if (!best) break;
            const std::size_t i = next++;
            storeOf(i).markRunning(tasks[i].id, best->info.host, best->info.code_version);
            AssignMessage a;
            a.task_id = first_wire + static_cast<std::int64_t>(i);
            a.spec = tasks[i].spec;
            a.run_file = (runs[source[i]] / tasks[i].spec.run_file).string();
            a.checkpoint_interval_s = opt.checkpoint_interval_s;
            s.outbox.post(static_cast<int>(best_rank), FarmTag::Assign, encode(a));
            best->held.push_back(i);
            if (opt.progress) opt.progress->started(i);
            busy = true;
        }
        std::size_t held = 0, alive = 0;
        for (std::size_t r = 1; r < s.workers.size(); ++r) {
            State::Worker& w = s.workers[r];
            if (w.lost) continue;
            if (secondsSince(w.last_heard) > s.options.heartbeat_timeout_s) {
                loseWorker(r);
                continue;
            }
            held += w.held.size();
            alive += w.stopping ? 0 : 1;
        }
        const bool nothing_to_hand_out = stopping || next >= tasks.size() || alive == 0;
        if (nothing_to_hand_out && held == 0) break;
        s.outbox.progress();
        if (opt.progress) opt.progress->tick(strain_done);
        if (opt.heartbeat) opt.heartbeat();
        if (!busy) pause();
    }
    s.outbox.flush(1.0);
    report.threads = slots();
    report.wall_s = secondsSince(t0);
    if (opt.progress) opt.progress->end(report.wall_s);
    return report;
}

// ---- ranks 1..K-1 ----

int serveFarm(const FarmOptions& options) {
    const int threads = options.threads > 0 ? options.threads : availableCpus();
    Outbox outbox;
    HelloMessage hello;
    hello.slots = threads;
    hello.pid = getpid();
    hello.host = options.host;
    hello.code_version = options.code_version;
    outbox.post(0, FarmTag::Hello, encode(hello));

    std::atomic<bool> stop{false};
    tbb::concurrent_queue<OutcomeMessage> outcomes;
    // Strain done per running task, written by its TBB thread, read here for the heartbeat.
    std::map<std::int64_t, std::shared_ptr<std::atomic<double>>> running;
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads) + 1);
    tbb::task_arena arena(threads, 0);
    tbb::task_group group;
    int ran = 0;
    bool shutting_down = false;
    auto last_heartbeat = Clock::now();
    try {
        for (;;) {
            bool busy = false;
            while (auto m = tryReceive(0)) {
                busy = true;
                // This rank's own signal first: a task assigned after it goes back untouched.
                if (options.stop && options.stop->load()) stop = true;
                if (m->tag == FarmTag::Stop) {
                    stop = true;
                } else if (m->tag == FarmTag::Shutdown) {
                    stop = true;
                    shutting_down = true;
                } else if (m->tag == FarmTag::Assign) {
                    auto a = std::make_shared<AssignMessage>(decodeAssign(m->bytes));
                    auto strain = std::make_shared<std::atomic<double>>(0.0);
                    running[a->task_id] = strain;
                    if (stop.load()) { // asked to stop: give the task back untouched
                        OutcomeMessage o;
                        o.task_id = a->task_id;
                        o.outcome.kind = TaskOutcome::Kind::Interrupted;
                        outcomes.push(std::move(o));
                        continue;
                    }
                    ++ran;
                    arena.execute([&, a, strain] {
                        group.run([&, a, strain] {
                            TaskRunOptions ro;
                            ro.checkpoint_interval_s = a->checkpoint_interval_s;
                            ro.code_version = options.code_version;
                            ro.stop = &stop;
                            ro.progress = [strain](double done, double) { strain->store(done); };
                            OutcomeMessage o;
                            o.task_id = a->task_id;
                            o.outcome = runTask(a->spec, a->run_file, ro);
                            outcomes.push(std::move(o));
                        });
                    });
                } else {
                    throw Error(ErrorCode::Internal, "farm: unexpected message from rank 0");
                }
            }
            if (options.stop && options.stop->load()) stop = true;
            OutcomeMessage o;
            while (outcomes.try_pop(o)) {
                running.erase(o.task_id);
                outbox.post(0, FarmTag::Outcome, encode(o));
                busy = true;
            }
            if (secondsSince(last_heartbeat) >= options.heartbeat_interval_s) {
                HeartbeatMessage h;
                h.stopping = stop.load();
                for (const auto& [task, strain] : running)
                    h.strain_done.emplace_back(task, strain->load());
                outbox.post(0, FarmTag::Heartbeat, encode(h));
                last_heartbeat = Clock::now();
            }
            outbox.progress();
            if (shutting_down && running.empty()) break;
            if (!busy) pause();
        }
    } catch (...) {
        stop = true;
        arena.execute([&] { group.wait(); });
        throw;
    }
    arena.execute([&] { group.wait(); });
    outbox.flush(5.0);
    return ran;
}

} // namespace jamsweep
