#pragma once
// Reruns finished tasks whose results lack the Sigma-Pi correlation and whose run files are gone
// (results of another machine, or from before schema 6), to write those files again. The engine is
// deterministic, across machines and builds that leave its arithmetic alone, so a rerun of the
// same task reproduces the recorded result bit for bit; planCorrelationFill then takes the
// correlation only if the new file holds exactly the recorded means and its samples replay to its
// accumulators. A rerun that reproduces nothing is reported and fills nothing.
//
// It writes only the run files of finished tasks, which a campaign running on the same database
// never touches, and reads the database only: so it needs no lock, and can run beside a campaign.
// Filling the database afterwards (applyCorrelationFill) needs the lock.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sweep/CorrelationFill.hpp"
#include "sweep/TaskRunner.hpp"

namespace jamsweep {

struct RerunOutcome {
    std::int64_t task = 0;
    enum class Kind { Reproduced, Differs, Failed, Interrupted } kind = Kind::Failed;
    std::string error; // Failed: why
    double wall_s = 0.0;
};

// The candidates at Gamma >= gamma_min, cheapest first, while they fit in max_cost particle-steps
// (all with max_cost <= 0).
std::vector<RerunCandidate> selectReruns(std::vector<RerunCandidate> candidates, double gamma_min,
                                         double max_cost);

// Reruns them, `threads` at a time, into runs_dir/<run file> (resuming an interrupted rerun's
// checkpoint), each worker taking the next in the order given, and calls done() from the worker
// that finished each (serialised). Stops early when options.stop is set; the unfinished ones come
// back Interrupted, their checkpoints kept.
std::vector<RerunOutcome>
rerunTasks(const std::vector<RerunCandidate>& reruns, const std::filesystem::path& runs_dir,
           int threads, const TaskRunOptions& options,
           const std::function<void(const RerunCandidate&, const RerunOutcome&)>& done);

} // namespace jamsweep
