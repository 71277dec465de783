#include "sweep/CorrelationRerun.hpp"

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <system_error>

#include "engine/Error.hpp"

namespace jamsweep {

namespace {

// The bounds hold within this relative tolerance, so that a value printed to 6 digits (as the
// plan prints them) selects its task: 10^-3.5 is 0.000316228 there.
constexpr double kBoundTolerance = 1e-5;

bool atLeast(double v, const std::optional<double>& lo) {
    return !lo || v >= *lo * (1.0 - kBoundTolerance);
}

bool atMost(double v, const std::optional<double>& hi) {
    return !hi || v <= *hi * (1.0 + kBoundTolerance);
}

} // namespace

bool inSelection(const SimulationConfig& config, const RerunSelection& selection) {
    if (!atLeast(config.shear_rate, selection.gamma_min) ||
        !atMost(config.shear_rate, selection.gamma_max))
        return false;
    if (!selection.nu_min && !selection.nu_max) return true;
    if (config.ensemble == Ensemble::ConstantPressure) return false;
    return atLeast(config.nu, selection.nu_min) && atMost(config.nu, selection.nu_max);
}

void validateSelection(const RerunSelection& selection) {
    const auto check = [](const char* name, const std::optional<double>& v, double most,
                          const char* wanted) {
        if (!v || (std::isfinite(*v) && *v > 0.0 && *v <= most)) return;
        char text[160];
        std::snprintf(text, sizeof text, "%s %g: must be %s", name, *v, wanted);
        throwInvalid(text);
    };
    const double huge = std::numeric_limits<double>::max();
    check("gamma_min", selection.gamma_min, huge, "a positive number");
    check("gamma_max", selection.gamma_max, huge, "a positive number");
    check("nu_min", selection.nu_min, 1.0, "a volume fraction in (0, 1]");
    check("nu_max", selection.nu_max, 1.0, "a volume fraction in (0, 1]");
    const auto refuseEmpty = [](const char* name, const std::optional<double>& lo,
                                const std::optional<double>& hi) {
        if (!lo || !hi || *lo <= *hi) return;
        char text[160];
        std::snprintf(text, sizeof text,
                      "%s_min %.6g is above %s_max %.6g: the range is empty, nothing to rerun",
                      name, *lo, name, *hi);
        throwInvalid(text);
    };
    refuseEmpty("gamma", selection.gamma_min, selection.gamma_max);
    refuseEmpty("nu", selection.nu_min, selection.nu_max);
    if (std::isnan(selection.max_cost)) throwInvalid("max_cost nan: must be a number");
}

std::vector<RerunCandidate> selectReruns(std::vector<RerunCandidate> candidates,
                                         const RerunSelection& selection) {
    validateSelection(selection);
    std::erase_if(candidates,
                  [&](const RerunCandidate& c) { return !inSelection(c.spec.config, selection); });
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const RerunCandidate& a, const RerunCandidate& b) { return a.spec.cost < b.spec.cost; });
    if (selection.max_cost <= 0.0) return candidates;
    std::vector<RerunCandidate> out;
    double left = selection.max_cost;
    for (RerunCandidate& c : candidates) {
        if (c.spec.cost > left) break; // the rest cost more still
        left -= c.spec.cost;
        out.push_back(std::move(c));
    }
    return out;
}

std::filesystem::path rerunPath(const std::filesystem::path& run_file) {
    return run_file.string() + ".rerun";
}

std::unique_ptr<ProcessLock> rerunLock(const std::filesystem::path& database) {
    return std::make_unique<ProcessLock>(database.string() + ".rerun");
}

std::vector<RerunOutcome>
rerunTasks(const std::vector<RerunCandidate>& reruns, const std::filesystem::path& runs_dir,
           int threads, const TaskRunOptions& options,
           const std::function<void(const RerunCandidate&, const RerunOutcome&)>& done) {
    return rerunTasks(reruns, std::vector<std::filesystem::path>(reruns.size(), runs_dir), threads,
                      options, done);
}

std::vector<RerunOutcome>
rerunTasks(const std::vector<RerunCandidate>& reruns,
           const std::vector<std::filesystem::path>& runs_dirs, int threads,
           const TaskRunOptions& options,
           const std::function<void(const RerunCandidate&, const RerunOutcome&)>& done) {
    if (threads < 1) throw Error(ErrorCode::InvalidInput, "threads must be at least 1");
    if (runs_dirs.size() != reruns.size())
        throw Error(ErrorCode::Internal, "rerunTasks: one runs directory per rerun");
    std::vector<RerunOutcome> out(reruns.size());
    std::mutex report;
    // `threads` workers, each taking the next rerun in the order given (cheapest first), so that
    // a run cut short has done the cheap ones: a shared counter, not parallel_for's halving.
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t i = next++; i < reruns.size(); i = next++) {
            const RerunCandidate& c = reruns[i];
            RerunOutcome& o = out[i];
            o.task = c.task;
            if (options.stop && options.stop->load()) {
                o.kind = RerunOutcome::Kind::NotStarted;
            } else {
                const std::filesystem::path target = runs_dirs[i] / c.spec.run_file;
                const std::filesystem::path side = rerunPath(target);
                const TaskOutcome t = runTask(c.spec, side, options);
                o.wall_s = t.wall_s;
                std::error_code ec;
                if (t.kind == TaskOutcome::Kind::Interrupted) {
                    o.kind = RerunOutcome::Kind::Interrupted;
                } else if (t.kind == TaskOutcome::Kind::Failed) {
                    o.kind = RerunOutcome::Kind::Failed;
                    o.error = t.error;
                    std::filesystem::remove(side, ec);
                } else if (!holdsRecorded(t.result[kSigma], t.result[kPi], c.recorded)) {
                    o.kind = RerunOutcome::Kind::Differs;
                    std::filesystem::remove(side, ec);
                } else {
                    std::filesystem::rename(side, target, ec);
                    if (ec) {
                        o.kind = RerunOutcome::Kind::Failed;
                        o.error = "cannot rename " + side.string() + ": " + ec.message();
                    } else {
                        o.kind = RerunOutcome::Kind::Reproduced;
                    }
                }
            }
            const std::lock_guard<std::mutex> lock(report);
            if (done) done(c, o);
        }
    };
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::task_group group;
        for (int k = 0; k < threads; ++k)
            group.run(work);
        group.wait();
    });
    return out;
}

} // namespace jamsweep
