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

// One run of the coordinator over its sources' tasks: the tasks in start order, who holds which,
// and what has been recorded. The coordinator's State outlives it (workers, lost ranks, wire ids).
class FarmCoordinator::Run {
public:
    Run(FarmCoordinator::State& s, std::vector<SweepSource> sources, const SweepOptions& opt);
    SweepReport run();

private:
    using Worker = FarmCoordinator::State::Worker;
    ResultStore& storeOf(std::size_t i) { return *m_sources[m_source[i]].store; }
    int slots() const;
    std::optional<std::size_t> release(Worker& w, std::int64_t wire_id);
    void handle(Received& m);
    void loseWorker(std::size_t rank);
    bool waitingForHellos() const;
    bool assignOne(); // false when no task or no free slot is left
    bool stopAsked() const { return m_opt.stop && m_opt.stop->load(); }

    FarmCoordinator::State& m_s;
    const SweepOptions& m_opt;
    std::vector<SweepSource> m_sources;
    std::vector<std::filesystem::path> m_runs; // each source's runs directory, absolute
    std::vector<TaskRow> m_tasks;
    std::vector<std::size_t> m_source; // whose task i is
    std::vector<std::string> m_labels;
    std::int64_t m_first_wire = 0; // task i travels as wire id m_first_wire + i
    std::map<std::int64_t, std::size_t> m_index_of;
    std::vector<std::atomic<double>> m_strain_done;
    SweepReport m_report;
    std::size_t m_next = 0;
    bool m_stopping = false;
};

FarmCoordinator::Run::Run(FarmCoordinator::State& s, std::vector<SweepSource> sources,
                          const SweepOptions& opt)
    : m_s(s), m_opt(opt), m_sources(std::move(sources)) {
    // All sources' tasks in one list, but those given up.
    for (SweepSource& k : m_sources) {
        m_runs.push_back(std::filesystem::absolute(k.store->runsDirectory()));
        const std::string db = databaseKey(*k.store);
        std::erase_if(k.tasks, [&](const TaskRow& t) {
            return m_s.given_up.count({db, t.id}) > 0;
        });
    }
    MergedTasks merged = mergeSources(m_sources, opt.order, m_runs);
    m_tasks = std::move(merged.tasks);
    m_source = std::move(merged.source);
    m_labels = std::move(merged.labels);
    m_first_wire = m_s.next_wire_id;
    m_s.next_wire_id += static_cast<std::int64_t>(m_tasks.size());
    for (std::size_t i = 0; i < m_tasks.size(); ++i)
        m_index_of[m_first_wire + static_cast<std::int64_t>(i)] = i;
    m_strain_done = std::vector<std::atomic<double>>(m_tasks.size());
    for (auto& v : m_strain_done)
        v.store(0.0);
}

int FarmCoordinator::Run::slots() const {
    int n = 0;
    for (const auto& w : m_s.workers)
        n += w.hello ? w.slots : 0;
    return std::max(n, 1);
}

std::optional<std::size_t> FarmCoordinator::Run::release(Worker& w, std::int64_t wire_id) {
    const auto it = m_index_of.find(wire_id);
    if (it == m_index_of.end()) return std::nullopt;
    const auto held = std::find(w.held.begin(), w.held.end(), it->second);
    if (held != w.held.end()) w.held.erase(held);
    return it->second;
}

void FarmCoordinator::Run::handle(Received& m) {
    Worker& w = m_s.workers.at(static_cast<std::size_t>(m.source));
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
            if (const auto it = m_index_of.find(task); it != m_index_of.end())
                m_strain_done[it->second].store(strain);
        break;
    }
    case FarmTag::Outcome: {
        const OutcomeMessage o = decodeOutcome(m.bytes);
        const std::optional<std::size_t> i = release(w, o.task_id);
        // Not in this run: a lost worker's late outcome for an earlier campaign; the task stays
        // pending for a later run.
        if (!i) break;
        // A late outcome of a lost worker is still the task's true outcome: its run file is
        // complete, and nobody else ran the task in this run.
        recordOutcome(storeOf(*i), m_tasks[*i].id, o.outcome, m_report);
        if (o.outcome.kind == TaskOutcome::Kind::Interrupted) w.stopping = true;
        if (m_opt.progress) m_opt.progress->finished(*i, o.outcome);
        break;
    }
    default:
        throw Error(ErrorCode::Internal,
                    "farm: unexpected message from rank " + std::to_string(m.source));
    }
}

void FarmCoordinator::Run::loseWorker(std::size_t rank) {
    Worker& w = m_s.workers[rank];
    w.lost = true;
    m_s.lost.push_back({static_cast<int>(rank), w.info.host, static_cast<int>(w.held.size())});
    if (m_s.options.on_lost) m_s.options.on_lost(m_s.lost.back(), secondsSince(w.last_heard));
    for (std::size_t i : w.held) {
        TaskOutcome o;
        o.kind = TaskOutcome::Kind::Interrupted;
        // Not known to be checkpointed: it resumes from its last periodic checkpoint.
        o.error = "its worker stopped answering; pending again, from its last checkpoint";
        // Its time on the task is lost with it: the task's CPU time becomes unknown, until a later
        // segment resumes from a checkpoint that carries the run's CPU time.
        storeOf(i).markInterrupted(m_tasks[i].id, 0.0, std::nullopt);
        m_s.given_up.insert({databaseKey(storeOf(i)), m_tasks[i].id});
        ++m_report.interrupted;
        if (m_opt.progress) m_opt.progress->finished(i, o);
    }
    w.held.clear();
}

// Every worker says hello once; the run waits for them (or their timeout) so the first tasks
// spread over all of them and the progress line knows the slots.
bool FarmCoordinator::Run::waitingForHellos() const {
    for (std::size_t r = 1; r < m_s.workers.size(); ++r) {
        const Worker& w = m_s.workers[r];
        if (!w.hello && !w.lost && secondsSince(w.last_heard) <= m_s.options.heartbeat_timeout_s)
            return true;
    }
    return false;
}

// The next task (longest first, or as ordered) to the worker with the most free slots.
bool FarmCoordinator::Run::assignOne() {
    if (m_next >= m_tasks.size()) return false;
    Worker* best = nullptr;
    std::size_t best_rank = 0;
    for (std::size_t r = 1; r < m_s.workers.size(); ++r) {
        Worker& w = m_s.workers[r];
        if (w.usable() && w.freeSlots() > 0 && (!best || w.freeSlots() > best->freeSlots()))
            best = &w, best_rank = r;
    }
    if (!best) return false;
    const std::size_t i = m_next++;
    storeOf(i).markRunning(m_tasks[i].id, best->info.host, best->info.code_version);
    AssignMessage a;
    a.task_id = m_first_wire + static_cast<std::int64_t>(i);
    a.spec = m_tasks[i].spec;
    a.run_file = (m_runs[m_source[i]] / m_tasks[i].spec.run_file).string();
    a.checkpoint_interval_s = m_opt.checkpoint_interval_s;
    m_s.outbox.post(static_cast<int>(best_rank), FarmTag::Assign, encode(a));
    best->held.push_back(i);
    if (m_opt.progress) m_opt.progress->started(i);
    return true;
}

SweepReport FarmCoordinator::Run::run() {
    const auto t0 = Clock::now();
    while (waitingForHellos() && !stopAsked()) {
        if (auto m = tryReceive(MPI_ANY_SOURCE))
            handle(*m);
        else
            pause();
    }
    if (m_opt.progress) m_opt.progress->begin(m_tasks, slots(), m_labels);
    if (m_opt.slots_known) m_opt.slots_known(slots());

    for (;;) {
        bool busy = false;
        if (!m_stopping && stopAsked()) {
            m_stopping = true;
            for (std::size_t r = 1; r < m_s.workers.size(); ++r)
                if (!m_s.workers[r].lost) m_s.outbox.post(static_cast<int>(r), FarmTag::Stop);
        }
        while (auto m = tryReceive(MPI_ANY_SOURCE)) {
            handle(*m);
            busy = true;
        }
        // None once a stop is asked for (a signal that came while the messages above were
        // handled: the next pass says so).
        while (!m_stopping && !stopAsked() && assignOne())
            busy = true;
        std::size_t held = 0, alive = 0;
        for (std::size_t r = 1; r < m_s.workers.size(); ++r) {
            Worker& w = m_s.workers[r];
            if (w.lost) continue;
            if (secondsSince(w.last_heard) > m_s.options.heartbeat_timeout_s) {
                loseWorker(r);
                continue;
            }
            held += w.held.size();
            alive += w.stopping ? 0 : 1;
        }
        const bool nothing_to_hand_out = m_stopping || m_next >= m_tasks.size() || alive == 0;
        if (nothing_to_hand_out && held == 0) break;
        m_s.outbox.progress();
        if (m_opt.progress) m_opt.progress->tick(m_strain_done);
        if (m_opt.heartbeat) m_opt.heartbeat();
        if (!busy) pause();
    }
    m_s.outbox.flush(1.0);
    m_report.threads = slots();
    m_report.wall_s = secondsSince(t0);
    if (m_opt.progress) m_opt.progress->end(m_report.wall_s);
    return m_report;
}

SweepReport FarmCoordinator::run(std::vector<SweepSource> sources, const SweepOptions& opt) {
    return Run(*m_state, std::move(sources), opt).run();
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
