#pragma once
// Runs one task to completion, or until asked to stop, with checkpoints in its HDF5 run file. It
// touches no database: the caller records the outcome (the scheduler's writer thread here, rank 0
// of an MPI farm later).
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "engine/Simulation.hpp"
#include "store/ResultStore.hpp"
#include "store/RunFile.hpp"

namespace jamsweep {

struct TaskOutcome {
    enum class Kind { Done, Failed, Interrupted } kind = Kind::Failed;
    SimulationResult result;
    std::string error;
    double wall_s = 0.0; // time spent in this process
    double cpu_s = 0.0;  // CPU time its thread got meanwhile (<= wall_s if shared)
    // CPU time of the whole run behind a Done or Interrupted outcome, this segment and those
    // before it whose work its checkpoint kept; nullopt if that checkpoint did not carry it.
    std::optional<double> run_cpu_s;
    bool resumed = false;             // continued from a checkpoint
    std::string resumed_from_version; // set when another build wrote that checkpoint
    std::uint64_t resumed_step = 0;
};

struct TaskRunOptions {
    double checkpoint_interval_s = 60.0;
    std::string code_version = "unknown";
    const std::atomic<bool>* stop = nullptr;
    // Called between chunks with the strain done and the total strain.
    std::function<void(double, double)> progress;
};

// The run file attribute that carries run_cpu_s from checkpoint to checkpoint.
inline constexpr std::string_view kRunCpuAttribute = "run_cpu_s";

RunParameters runParameters(const TaskSpec& spec, const std::string& code_version);

TaskOutcome runTask(const TaskSpec& spec, const std::filesystem::path& run_file,
                    const TaskRunOptions& options);

} // namespace jamsweep
