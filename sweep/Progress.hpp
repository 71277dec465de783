#pragma once
// Progress of a sweep: on a terminal a live status line (tasks done/running/failed, the strain of
// the running tasks, the ETA); otherwise one plain log line per event.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct TaskOutcome;

// Between progress lines when the output is not a terminal (the default of run --log-interval).
inline constexpr double kDefaultLogIntervalS = 600.0;

class Progress {
public:
    using TimePoint = std::chrono::steady_clock::time_point;
    // The time the ETA is measured by: the steady clock, or a test's own.
    using Clock = std::function<TimePoint()>;

    // live: redraw one line with '\r'; otherwise print log lines.
    Progress(
        std::FILE* out, bool live, double log_interval_s = kDefaultLogIntervalS,
        Clock clock = [] { return std::chrono::steady_clock::now(); })
        : m_out(out), m_live(live), m_log_interval(log_interval_s), m_clock(std::move(clock)) {}

    // labels (one per task, or none): named after the task in its lines, when a sweep runs the
    // tasks of several databases.
    void begin(const std::vector<TaskRow>& tasks, int threads,
               std::vector<std::string> labels = {});
    void started(std::size_t index);
    void finished(std::size_t index, const TaskOutcome& outcome);
    void tick(const std::vector<std::atomic<double>>& strain_done);
    void end(double wall_s);

private:
    std::string describe(std::size_t index) const;
    // The fraction of a finished task's strain that was done before this process ran it.
    double startFraction(std::size_t index, const TaskOutcome& outcome) const;
    void clearLine();
    void stamp(); // the UTC time before a log line (not on a terminal)

    std::FILE* m_out;
    bool m_live;
    std::chrono::duration<double> m_log_interval;
    Clock m_clock;
    const std::vector<TaskRow>* m_tasks = nullptr;
    std::vector<std::string> m_labels;
    std::vector<int> m_state; // 0 waiting, 1 running, 2 done, 3 failed, 4 interrupted
    // The fraction of each running task's strain done when this process first saw it run: a
    // task resumed from a checkpoint brings work done by an earlier process, which the ETA must
    // not count as this process's speed. Negative until seen; approximate (the first report
    // comes after a chunk, or under MPI after a heartbeat), exact once the task finishes.
    std::vector<double> m_baseline;
    int m_threads = 1;
    int m_done = 0, m_failed = 0, m_running = 0, m_interrupted = 0;
    double m_done_cost = 0.0; // cost of the work this process finished
    // Seconds of running tasks summed over the slots (one task a slot), for the work a slot does
    // in a second: the largest task left takes its own time on one slot, whatever the rest.
    double m_slot_s = 0.0;
    TimePoint m_start, m_last_draw, m_last_count;
    void countSlots(); // adds the running tasks' time since the last count to m_slot_s
};

std::string formatDuration(double seconds);

} // namespace jamsweep
