#include "sweep/CorrelationFill.hpp"

#include <cmath>
#include <map>
#include <system_error>
#include <vector>

#include "engine/BlockingCovariance.hpp"
#include "engine/Error.hpp"

namespace jamsweep {

double correlationFromSeries(const TimeSeries& series, std::uint64_t equilibration_steps,
                             const SimulationSnapshot& end) {
    std::vector<double> sigma, pi;
    for (std::size_t i = 0; i < series.size(); ++i)
        if (series.step[i] > equilibration_steps) {
            sigma.push_back(series.values[kSigma][i]);
            pi.push_back(series.values[kPi][i]);
        }
    return replayedCorrelation(sigma, pi, end.stats[kSigma], end.stats[kPi]);
}

CorrelationFillReport fillCorrelations(ResultStore& store) {
    CorrelationFillReport report;
    const std::vector<std::int64_t> ids = store.resultsWithoutCorrelation();
    report.without = static_cast<std::int64_t>(ids.size());
    if (ids.empty()) return report;
    // The tasks' specs, through their campaigns (a task in two campaigns is one task).
    std::map<std::int64_t, TaskSpec> specs;
    for (const StoredCampaign& c : store.campaigns())
        for (const TaskRow& t : store.campaignTasks(c.id))
            specs.emplace(t.id, t.spec);
    for (std::int64_t id : ids) {
        const auto it = specs.find(id);
        if (it == specs.end()) {
            ++report.unusable; // in no campaign: nothing says where its file is
            continue;
        }
        const TaskSpec& spec = it->second;
        const std::filesystem::path path = store.runsDirectory() / spec.run_file;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) {
            ++report.no_file;
            continue;
        }
        RunFileContents file;
        try {
            file = RunFile::read(path);
        } catch (const Error&) {
            ++report.unusable;
            continue;
        }
        const AttributeValue* key = file.parameters.find("task_key");
        if (!key || !std::get_if<std::string>(key) || *std::get_if<std::string>(key) != spec.key ||
            !file.checkpoint) {
            ++report.unusable;
            continue;
        }
        const double rho =
            correlationFromSeries(file.series, equilibrationSteps(spec.config), *file.checkpoint);
        if (!std::isfinite(rho)) {
            ++report.not_matching;
            continue;
        }
        store.setSigmaPiCorrelation(id, rho);
        ++report.filled;
    }
    return report;
}

} // namespace jamsweep
