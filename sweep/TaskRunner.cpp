#include "sweep/TaskRunner.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <system_error>

#include "engine/Error.hpp"
#include "sweep/CorrelationFill.hpp"

namespace jamsweep {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

// CPU time of the calling thread: a task runs on one thread, so this is what it got of a core.
double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Steps per chunk: 5e5 particle-steps, 0.02 to 0.1 s of work on the machines we ran, so a stop
// request is seen quickly and a task of a second checkpoints several times (a chunk costs a clock
// read and the stop flag: nothing measurable).
std::uint64_t chunkSteps(const SimulationConfig& c) {
    return std::max<std::uint64_t>(1, 500'000 / std::max<std::size_t>(c.n, 1));
}

} // namespace

RunParameters runParameters(const TaskSpec& spec, const std::string& code_version) {
    const SimulationConfig& c = spec.config;
    RunParameters p;
    p.set("task_key", spec.key);
    p.set("task_hash", spec.hash);
    p.set("law", std::string(lawName(c.law)));
    p.set("n", static_cast<std::int64_t>(c.n));
    p.set("eta", c.eta);
    p.set("dt", effectiveTimeStep(c));
    p.set("skin", c.skin);
    p.set("nu", c.nu);
    p.set("gamma", c.shear_rate);
    p.set("seed", static_cast<std::int64_t>(c.seed));
    p.set("equilibrate_strain", c.equilibrate_strain);
    p.set("production_strain", c.production_strain);
    p.set("sample_interval", static_cast<std::int64_t>(sampleInterval(c)));
    if (c.ensemble == Ensemble::ConstantPressure) { // constant-volume files keep their parameters
        p.set("ensemble", std::string(ensembleName(c.ensemble)));
        p.set("pi_target", c.pi_target);
        p.set("barostat_strain", c.barostat_strain);
    }
    p.set("code_version", code_version);
    return p;
}

TaskOutcome runTask(const TaskSpec& spec, const std::filesystem::path& run_file,
                    const TaskRunOptions& options) {
    const auto t0 = Clock::now();
    const double cpu0 = threadCpuSeconds();
    TaskOutcome out;
    const RunParameters params = runParameters(spec, options.code_version);
    // CPU time of the work since the run began, carried from checkpoint to checkpoint in the run
    // file, so that a task whose process was killed still gets the CPU time of the work that
    // counts (the segment after its last checkpoint is redone, and not counted). Unknown when the
    // checkpoint it continues carries none (written before this attribute existed).
    std::optional<double> carried_cpu = 0.0;
    auto write = [&](const TimeSeries& series, const SimulationSnapshot& snap) {
        RunParameters p = params;
        if (carried_cpu)
            p.set(std::string(kRunCpuAttribute), *carried_cpu + threadCpuSeconds() - cpu0);
        RunFile::write(run_file, p, series, &snap);
    };
    try {
        std::unique_ptr<Simulation> sim;
        TimeSeries series;
        std::error_code ec;
        // A process killed while writing leaves "<file>.tmp.<pid>"; only this task writes here (the
        // database lock keeps other campaign processes out, and a rerun of a finished task writes
        // "<file>.rerun" under the database's rerun lock), so any such file is stale.
        const std::string stale_prefix = run_file.filename().string() + ".tmp.";
        if (std::filesystem::is_directory(run_file.parent_path(), ec))
            for (const auto& entry :
                 std::filesystem::directory_iterator(run_file.parent_path(), ec))
                if (entry.path().filename().string().rfind(stale_prefix, 0) == 0)
                    std::filesystem::remove(entry.path(), ec);
        if (std::filesystem::exists(run_file, ec)) {
            // A run file from an interrupted run: continue from its checkpoint if it is this
            // task's.
            try {
                RunFileContents contents = RunFile::read(run_file);
                const AttributeValue* key = contents.parameters.find("task_key");
                if (contents.checkpoint && key && std::get_if<std::string>(key) &&
                    *std::get_if<std::string>(key) == spec.key) {
                    sim = std::make_unique<Simulation>(spec.config, *contents.checkpoint);
                    series = std::move(contents.series);
                    out.resumed = true;
                    out.resumed_step = sim->step();
                    const AttributeValue* cpu = contents.parameters.find(kRunCpuAttribute);
                    carried_cpu = cpu && std::get_if<double>(cpu)
                                      ? std::optional<double>(*std::get_if<double>(cpu))
                                      : std::nullopt;
                    // Continuing another build's checkpoint is allowed (the physics is the same),
                    // but the result is then bitwise that of neither build alone: say so.
                    const AttributeValue* version = contents.parameters.find("code_version");
                    if (version && std::get_if<std::string>(version) &&
                        *std::get_if<std::string>(version) != options.code_version)
                        out.resumed_from_version = *std::get_if<std::string>(version);
                }
            } catch (const Error&) {
                sim.reset(); // unreadable: start again, the file is replaced atomically below
                carried_cpu = 0.0;
            }
        }
        if (!sim) sim = std::make_unique<Simulation>(spec.config);
        const SampleSink sink = [&series](const Sample& s, Phase) { series.append(s); };
        const double total_strain = spec.config.equilibrate_strain + spec.config.production_strain;
        const std::uint64_t chunk = chunkSteps(spec.config);
        auto last_checkpoint = Clock::now();
        while (!sim->finished()) {
            if (options.stop && options.stop->load(std::memory_order_relaxed)) {
                write(series, sim->snapshot());
                out.kind = TaskOutcome::Kind::Interrupted;
                out.wall_s = seconds(Clock::now() - t0);
                out.cpu_s = threadCpuSeconds() - cpu0;
                if (carried_cpu) out.run_cpu_s = *carried_cpu + out.cpu_s;
                return out;
            }
            sim->advance(chunk, sink);
            if (options.progress)
                options.progress(sim->box().shearRate() * sim->timeStep() * sim->step(),
                                 total_strain);
            if (seconds(Clock::now() - last_checkpoint) >= options.checkpoint_interval_s &&
                !sim->finished()) {
                write(series, sim->snapshot());
                last_checkpoint = Clock::now();
            }
        }
        // The final file keeps the end state as its checkpoint: if the process dies before the
        // database records the result, the rerun finds the task finished and only records it.
        const SimulationSnapshot end = sim->snapshot();
        write(series, end);
        out.result = sim->result();
        // Continued from an older build's checkpoint, which lacked the Sigma-Pi co-moments: the
        // file's series holds every sample of the run, so they can be recomputed exactly.
        if (!std::isfinite(out.result.sigma_pi_correlation))
            out.result.sigma_pi_correlation =
                correlationFromSeries(series, sim->equilibrationStepCount(), end).rho;
        out.kind = TaskOutcome::Kind::Done;
    } catch (const Error& e) {
        out.kind = TaskOutcome::Kind::Failed;
        out.error = e.what();
    } catch (const std::exception& e) {
        out.kind = TaskOutcome::Kind::Failed;
        out.error = std::string("internal error: ") + e.what();
    }
    out.wall_s = seconds(Clock::now() - t0);
    out.cpu_s = threadCpuSeconds() - cpu0;
    if (carried_cpu && out.kind == TaskOutcome::Kind::Done)
        out.run_cpu_s = *carried_cpu + out.cpu_s;
    return out;
}

} // namespace jamsweep
