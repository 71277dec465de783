#pragma once
// Reruns finished tasks whose results lack the Sigma-Pi correlation and whose run files are gone
// (results of another machine, or from before schema 6), to write those files again. A run is
// bitwise reproducible for a given build, and other builds and machines often reproduce it: so a
// rerun is kept only if it reproduces the recorded means and errors of Sigma and Pi bit for bit,
// and planCorrelationFill then checks the file again (its final step, the same estimates, and its
// samples replaying to its accumulators) before it takes the correlation.
//
// It writes only the run files of finished tasks, which a campaign running on the same database
// never touches, and reads the database only: so it takes the database's rerun lock, not its
// campaign lock, and can run beside a campaign. Filling the database afterwards
// (applyCorrelationFill) needs the campaign lock.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "store/ProcessLock.hpp"
#include "sweep/CorrelationFill.hpp"
#include "sweep/TaskRunner.hpp"

namespace jamsweep {

struct RerunOutcome {
    std::int64_t task = 0;
    // Reproduced: its file is now <run file>; Differs and Failed: nothing is left of it;
    // Interrupted: its checkpoint is kept in <run file>.rerun; NotStarted: stopped before it.
    enum class Kind {
        Reproduced,
        Differs,
        Failed,
        Interrupted,
        NotStarted
    } kind = Kind::NotStarted;
    std::string error; // Failed: why
    double wall_s = 0.0;
};

// The name a rerun writes until it has reproduced the result: <run file>.rerun.
std::filesystem::path rerunPath(const std::filesystem::path& run_file);

// Which reruns to take. The ranges are closed (within a relative 1e-5, so that a bound typed from
// a value printed to 6 digits selects its task); unset bounds are open.
struct RerunSelection {
    std::optional<double> gamma_min, gamma_max;
    // A constant-pressure task has no set nu (it finds its own), so either bound leaves it out.
    std::optional<double> nu_min, nu_max;
    double max_cost = 0.0; // particle-steps; <= 0: no budget
};

// Throws Error(InvalidInput) for a bound that is not a positive number (nu: in (0, 1]), or an
// empty range (a minimum above its maximum), naming the field.
void validateSelection(const RerunSelection& selection);

// Whether a task's parameters fall in the selection's ranges.
bool inSelection(const SimulationConfig& config, const RerunSelection& selection);

// The candidates in the selection's ranges (validated first), cheapest first, while they fit in
// its max_cost particle-steps (all with max_cost <= 0).
std::vector<RerunCandidate> selectReruns(std::vector<RerunCandidate> candidates,
                                         const RerunSelection& selection);

// Reruns them, `threads` at a time, each worker taking the next in the order given, and calls
// done() from the worker that finished each (serialised). A rerun writes runs_dir/<run file>.rerun
// (continuing an interrupted rerun's checkpoint there) and renames it over <run file> only when
// it reproduced the recorded means and errors bit for bit: so <run file> of a finished task is
// always the run the database holds, whatever reads it. Stops early when options.stop is set.
// The caller holds the rerun lock (rerunLock), so that two reruns of one database do not meet.
std::vector<RerunOutcome>
rerunTasks(const std::vector<RerunCandidate>& reruns, const std::filesystem::path& runs_dir,
           int threads, const TaskRunOptions& options,
           const std::function<void(const RerunCandidate&, const RerunOutcome&)>& done);

// The same over the reruns of several databases, in one pool: reruns[i] writes into runs_dirs[i].
// done's candidate is reruns[i] itself, so &c - reruns.data() is its index.
std::vector<RerunOutcome>
rerunTasks(const std::vector<RerunCandidate>& reruns,
           const std::vector<std::filesystem::path>& runs_dirs, int threads,
           const TaskRunOptions& options,
           const std::function<void(const RerunCandidate&, const RerunOutcome&)>& done);

// The lock of a database's reruns: an exclusive flock on "<db>.rerun.lock", which the campaign's
// own lock ("<db>.lock") does not touch. Throws Error(Storage) when another process holds it.
std::unique_ptr<ProcessLock> rerunLock(const std::filesystem::path& database);

} // namespace jamsweep
