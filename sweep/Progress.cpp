#include "sweep/Progress.hpp"

#include <algorithm>
#include <cmath>

#include "store/UtcTime.hpp"
#include "sweep/TaskRunner.hpp"

namespace jamsweep {

std::string formatDuration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    char buf[32];
    const long t = std::lround(s);
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
    else if (t >= 60)
        std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%lds", t);
    return buf;
}

std::string Progress::describe(std::size_t i) const {
    const SimulationConfig& c = (*m_tasks)[i].spec.config;
    char buf[160];
    const bool cp = c.ensemble == Ensemble::ConstantPressure;
    std::snprintf(buf, sizeof buf, "%s %s=%.6g Gamma=%.3g seed=%llu",
                  std::string(lawName(c.law)).c_str(), cp ? "Pi" : "nu", cp ? c.pi_target : c.nu,
                  c.shear_rate, static_cast<unsigned long long>(c.seed));
    if (i < m_labels.size() && !m_labels[i].empty()) return buf + (" [" + m_labels[i] + "]");
    return buf;
}

void Progress::clearLine() {
    if (m_live) std::fprintf(m_out, "\r\033[K");
}

void Progress::stamp() {
    // A log (nohup, a batch job) is read hours later: every line says when it was written.
    if (!m_live) std::fprintf(m_out, "%s ", utcNow().c_str());
}

void Progress::begin(const std::vector<TaskRow>& tasks, int threads,
                     std::vector<std::string> labels) {
    m_tasks = &tasks;
    m_labels = std::move(labels);
    m_threads = threads;
    m_state.assign(tasks.size(), 0);
    m_baseline.assign(tasks.size(), -1.0);
    // A Progress may see more than one sweep: each begin() starts the counts afresh.
    m_done = m_failed = m_running = m_interrupted = 0;
    m_done_cost = 0.0;
    m_slot_s = 0.0;
    m_start = m_last_draw = m_last_count = m_clock();
    stamp();
    std::fprintf(m_out, "jamsweep: %zu task%s to run on %d thread%s\n", tasks.size(),
                 tasks.size() == 1 ? "" : "s", threads, threads == 1 ? "" : "s");
    std::fflush(m_out);
}

void Progress::countSlots() {
    const auto now = m_clock();
    m_slot_s += m_running * std::chrono::duration<double>(now - m_last_count).count();
    m_last_count = now;
}

void Progress::started(std::size_t i) {
    countSlots();
    m_state[i] = 1;
    ++m_running;
    if (!m_live) {
        stamp();
        std::fprintf(m_out, "start  %s\n", describe(i).c_str());
        std::fflush(m_out);
    }
}

double Progress::startFraction(std::size_t i, const TaskOutcome& o) const {
    if (!o.resumed) return 0.0;
    const SimulationConfig& c = (*m_tasks)[i].spec.config;
    const double total = c.equilibrate_strain + c.production_strain;
    const double strain =
        std::abs(c.shear_rate) * effectiveTimeStep(c) * static_cast<double>(o.resumed_step);
    return total > 0.0 ? std::clamp(strain / total, 0.0, 1.0) : 0.0;
}

void Progress::finished(std::size_t i, const TaskOutcome& o) {
    countSlots();
    --m_running;
    clearLine();
    stamp();
    switch (o.kind) {
    case TaskOutcome::Kind::Done:
        m_state[i] = 2, ++m_done;
        // Only the part run here. The outcome knows where the task started: 0 for a fresh one,
        // the checkpoint's step for a resumed one (which may end before any tick saw it run).
        m_done_cost += (*m_tasks)[i].spec.cost * (1.0 - startFraction(i, o));
        std::fprintf(m_out, "done   %s: Sigma=%.5g±%.2g Pi=%.5g±%.2g (%s%s%s)\n",
                     describe(i).c_str(), o.result[kSigma].mean, o.result[kSigma].error,
                     o.result[kPi].mean, o.result[kPi].error, formatDuration(o.wall_s).c_str(),
                     o.resumed ? ", resumed from a checkpoint" : "",
                     o.resumed_from_version.empty()
                         ? ""
                         : (" written by build " + o.resumed_from_version).c_str());
        break;
    case TaskOutcome::Kind::Failed:
        m_state[i] = 3, ++m_failed;
        std::fprintf(m_out, "FAILED %s: %s\n", describe(i).c_str(), o.error.c_str());
        break;
    case TaskOutcome::Kind::Interrupted:
        m_state[i] = 4, ++m_interrupted;
        if (o.error.empty())
            std::fprintf(m_out, "saved  %s: checkpointed\n", describe(i).c_str());
        else // given up on (a lost MPI worker's task), not known to be saved just now
            std::fprintf(m_out, "lost   %s: %s\n", describe(i).c_str(), o.error.c_str());
        break;
    }
    std::fflush(m_out);
}

void Progress::tick(const std::vector<std::atomic<double>>& strain_done) {
    // A terminal gets a live line four times a second; a log file (a background campaign, a batch
    // job) a progress line every ten minutes, so hours-long tasks are not silent until they end.
    // The first strain a running task reports is where it starts (0, or its checkpoint's).
    for (std::size_t i = 0; i < m_state.size(); ++i)
        if (m_state[i] == 1 && m_baseline[i] < 0.0) {
            const double done = strain_done[i].load();
            const SimulationConfig& c = (*m_tasks)[i].spec.config;
            if (done > 0.0)
                m_baseline[i] = std::min(1.0, done / (c.equilibrate_strain + c.production_strain));
        }
    countSlots();
    const auto now = m_clock();
    const std::chrono::duration<double> interval =
        m_live ? std::chrono::duration<double>(0.25) : m_log_interval;
    if (now - m_last_draw < interval) return;
    m_last_draw = now;
    // ETA = elapsed * (work left) / (work done by this process), in particle-steps.
    double running_here = 0.0, running_left = 0.0, largest_left = 0.0;
    std::string strains;
    int shown = 0;
    for (std::size_t i = 0; i < m_state.size(); ++i) {
        if (m_state[i] != 1) continue;
        const SimulationConfig& c = (*m_tasks)[i].spec.config;
        const double total = c.equilibrate_strain + c.production_strain;
        const double done = strain_done[i].load();
        const double fraction = std::min(1.0, done / total);
        const double cost = (*m_tasks)[i].spec.cost;
        running_here += cost * std::max(0.0, fraction - std::max(0.0, m_baseline[i]));
        running_left += cost * (1.0 - fraction);
        // Only once it has reported its strain: before that, a task resumed from a checkpoint
        // would count whole.
        if (m_baseline[i] >= 0.0) largest_left = std::max(largest_left, cost * (1.0 - fraction));
        if (shown++ < 4) {
            char buf[48];
            std::snprintf(buf, sizeof buf, " %.2f/%.3g", done, total);
            strains += buf;
        }
    }
    // A waiting task counts whole, even if it holds a checkpoint: slightly pessimistic.
    double waiting = 0.0;
    for (std::size_t i = 0; i < m_state.size(); ++i)
        if (m_state[i] == 0) waiting += (*m_tasks)[i].spec.cost;
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    const double here = m_done_cost + running_here;
    // The work left at this process's pace, but no sooner than the largest running task's rest
    // alone on one slot, at the pace of a slot (the last long task of a sweep runs on one core;
    // alone it may run faster than under full load, on SMT cores say, so this errs long). Waiting
    // tasks are left out of it: one may hold a checkpoint this object cannot see.
    const double eta =
        here > 0 && m_slot_s > 0
            ? std::max(elapsed * (waiting + running_left) / here, largest_left * m_slot_s / here)
            : NAN;
    stamp();
    std::fprintf(m_out, "%s[%d/%zu done, %d running, %d failed] strain%s  ETA %s%s",
                 m_live ? "\r\033[K" : "progress ", m_done, m_state.size(), m_running, m_failed,
                 strains.c_str(), formatDuration(eta).c_str(), m_live ? "" : "\n");
    std::fflush(m_out);
}

void Progress::end(double wall_s) {
    clearLine();
    stamp();
    std::fprintf(m_out, "jamsweep: %d done, %d failed, %d interrupted in %s\n", m_done, m_failed,
                 m_interrupted, formatDuration(wall_s).c_str());
    std::fflush(m_out);
}

} // namespace jamsweep
