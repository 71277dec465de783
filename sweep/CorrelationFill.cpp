#include "sweep/CorrelationFill.hpp"

#include <cmath>
#include <map>
#include <system_error>

#include "engine/Error.hpp"

namespace jamsweep {

ReplayedCorrelation correlationFromSeries(const TimeSeries& series,
                                          std::uint64_t equilibration_steps,
                                          const SimulationSnapshot& end) {
    std::vector<double> sigma, pi;
    for (std::size_t i = 0; i < series.size(); ++i)
        if (series.step[i] > equilibration_steps) {
            sigma.push_back(series.values[kSigma][i]);
            pi.push_back(series.values[kPi][i]);
        }
    return replayedCorrelation(sigma, pi, end.stats[kSigma], end.stats[kPi]);
}

bool holdsRecorded(const Estimate& sigma, const Estimate& pi, const RecordedMeans& recorded) {
    const auto same = [](const Estimate& e, double mean, const std::optional<double>& error) {
        return e.mean == mean && (!error || e.error == *error);
    };
    return same(sigma, recorded.sigma, recorded.sigma_err) &&
           same(pi, recorded.pi, recorded.pi_err);
}

CorrelationFillPlan planCorrelationFill(ResultStore& store) {
    CorrelationFillPlan plan;
    const std::vector<RecordedMeans> results = store.resultsWithoutCorrelation();
    plan.without = static_cast<std::int64_t>(results.size());
    if (results.empty()) return plan;
    // The tasks' specs, through their campaigns (a task in two campaigns is one task).
    std::map<std::int64_t, TaskSpec> specs;
    for (const StoredCampaign& c : store.campaigns())
        for (const TaskRow& t : store.campaignTasks(c.id))
            specs.emplace(t.id, t.spec);
    for (const RecordedMeans& result : results) {
        const auto it = specs.find(result.task);
        if (it == specs.end()) {
            ++plan.unusable; // in no campaign: its protocol is not at hand
            continue;
        }
        const TaskSpec& spec = it->second;
        const std::filesystem::path path = store.runsDirectory() / spec.run_file;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) {
            ++plan.no_file;
            plan.rerunnable.push_back({result.task, spec, result});
            continue;
        }
        RunFileContents file;
        try {
            file = RunFile::read(path);
        } catch (const Error&) {
            ++plan.unusable;
            continue;
        }
        const AttributeValue* key = file.parameters.find("task_key");
        if (!key || !std::get_if<std::string>(key) || *std::get_if<std::string>(key) != spec.key) {
            ++plan.unusable;
            continue;
        }
        // The file must hold the result the database recorded: the run's last step, and the
        // same means and errors of Sigma and Pi (a stale file of an earlier, partial attempt
        // would not, nor another build's whose error rule picks another blocking level).
        const std::uint64_t equil = equilibrationSteps(spec.config);
        const auto holdsResult = [&](const SimulationSnapshot& end) {
            if (end.step != equil + productionSteps(spec.config)) return false;
            BlockingAccumulator s, p;
            s.restore(end.stats[kSigma]);
            p.restore(end.stats[kPi]);
            return holdsRecorded(s.estimate(), p.estimate(), result);
        };
        if (!file.checkpoint || !holdsResult(*file.checkpoint)) {
            ++plan.not_final;
            plan.rerunnable.push_back({result.task, spec, result});
            continue;
        }
        const ReplayedCorrelation r = correlationFromSeries(file.series, equil, *file.checkpoint);
        if (!r.matches)
            ++plan.not_matching;
        else if (!std::isfinite(r.rho))
            ++plan.no_correlation;
        else
            plan.fills.emplace_back(result.task, r.rho);
    }
    return plan;
}

void applyCorrelationFill(ResultStore& store, const CorrelationFillPlan& plan) {
    for (const auto& [task, rho] : plan.fills)
        store.setSigmaPiCorrelation(task, rho);
}

} // namespace jamsweep
