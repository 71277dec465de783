#include "sweep/Scheduler.hpp"

#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "sweep/TaskRunner.hpp"

namespace jamsweep {

namespace {

struct Event {
    enum class Kind { Started, Finished } kind;
    std::size_t index;
    TaskOutcome outcome;
};

} // namespace

SweepReport runSweep(ResultStore& store, std::vector<TaskRow> tasks, const SweepOptions& options) {
    std::vector<SweepSource> one(1);
    one[0].store = &store;
    one[0].tasks = std::move(tasks);
    return runSweep(std::move(one), options);
}

MergedTasks mergeSources(std::vector<SweepSource>& sources, TaskOrder order,
                         const std::vector<std::filesystem::path>& runs) {
    std::vector<TaskRow> tasks;
    std::vector<std::size_t> source;
    for (std::size_t s = 0; s < sources.size(); ++s)
        for (TaskRow& t : sources[s].tasks) {
            tasks.push_back(std::move(t));
            source.push_back(s);
        }
    for (SweepSource& s : sources)
        s.tasks.clear();
    const std::vector<std::size_t> start = taskStartOrder(tasks, order, [&](std::size_t k) {
        std::error_code ec; // unreadable counts as not started: the task starts afresh
        return std::filesystem::exists(runs[source[k]] / tasks[k].spec.run_file, ec);
    });
    MergedTasks m;
    for (std::size_t k : start) {
        m.tasks.push_back(std::move(tasks[k]));
        m.source.push_back(source[k]);
        m.labels.push_back(sources[source[k]].label);
    }
    return m;
}

SweepReport runSweep(std::vector<SweepSource> sources, const SweepOptions& options) {
    SweepReport report;
    const int threads = options.threads > 0
                            ? options.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    report.threads = threads;
    // All sources' tasks in one list, in the order they start; source[k] says whose task k is.
    std::vector<std::filesystem::path> runs;
    for (const SweepSource& s : sources)
        runs.push_back(s.store->runsDirectory());
    MergedTasks merged = mergeSources(sources, options.order, runs);
    std::vector<TaskRow>& tasks = merged.tasks;
    const std::vector<std::size_t>& source = merged.source;
    const std::vector<std::string>& labels = merged.labels;
    const auto t0 = std::chrono::steady_clock::now();

    // Workers watch this flag: set when the user asks to stop, or when recording fails.
    std::atomic<bool> stop{false};
    auto stopRequested = [&] { return options.stop && options.stop->load(); };
    std::atomic<std::size_t> next{0};
    std::atomic<int> active{0};
    tbb::concurrent_queue<Event> events;
    std::vector<std::atomic<double>> strain_done(tasks.size());
    for (auto& s : strain_done)
        s.store(0.0);

    // Every slot goes to workers: the calling thread stays outside the arena as the writer.
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads) + 1);
    tbb::task_arena arena(threads, 0);
    tbb::task_group group;
    auto worker = [&]() {
        for (;;) {
            if (stop.load() || stopRequested()) break;
            const std::size_t i = next.fetch_add(1);
            if (i >= tasks.size()) break;
            events.push({Event::Kind::Started, i, {}});
            TaskRunOptions run_options;
            run_options.checkpoint_interval_s = options.checkpoint_interval_s;
            run_options.code_version = options.code_version;
            run_options.stop = &stop;
            run_options.progress = [&strain_done, i](double done, double) {
                strain_done[i].store(done);
            };
            TaskOutcome outcome =
                runTask(tasks[i].spec, runs[source[i]] / tasks[i].spec.run_file, run_options);
            events.push({Event::Kind::Finished, i, std::move(outcome)});
        }
        --active;
    };
    active = threads;
    arena.execute([&] {
        for (int t = 0; t < threads; ++t)
            group.run(worker);
    });

    if (options.progress) options.progress->begin(tasks, threads, labels);
    auto drain = [&]() {
        Event e;
        while (events.try_pop(e)) {
            const TaskRow& task = tasks[e.index];
            ResultStore& store = *sources[source[e.index]].store;
            if (e.kind == Event::Kind::Started) {
                store.markRunning(task.id, options.host, options.code_version);
                if (options.progress) options.progress->started(e.index);
                continue;
            }
            const TaskOutcome& o = e.outcome;
            recordOutcome(store, task.id, o, report);
            if (options.progress) options.progress->finished(e.index, o);
        }
    };
    try {
        while (active.load() > 0) {
            if (stopRequested()) stop = true;
            drain();
            if (options.progress) options.progress->tick(strain_done);
            if (options.heartbeat) options.heartbeat();
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        arena.execute([&] { group.wait(); });
        drain();
    } catch (...) {
        // A database refused a write: stop the workers (they checkpoint) before unwinding.
        stop = true;
        arena.execute([&] { group.wait(); });
        throw;
    }
    report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (options.progress) options.progress->end(report.wall_s);
    return report;
}

} // namespace jamsweep
