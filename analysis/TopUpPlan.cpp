#include "analysis/TopUpPlan.hpp"
#include "analysis/NumberText.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/Error.hpp"
#include "engine/SimulationConfig.hpp"

namespace jamsweep::analysis {

std::size_t TopUpPlan::newRuns() const {
    std::size_t n = 0;
    for (const TopUpPoint& p : points)
        n += p.new_seeds.size();
    return n;
}

std::size_t TopUpPlan::pointsWithNewRuns() const {
    std::size_t n = 0;
    for (const TopUpPoint& p : points)
        n += p.new_seeds.empty() ? 0 : 1;
    return n;
}

namespace {

std::string strains(double equilibrate, double production) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%g + %g", equilibrate, production);
    return buf;
}

template <class Row>
bool sameModel(const Row& r, const ModelKey& m) {
    return r.law == m.law && r.n == m.n && r.eta == m.eta && r.dt == m.dt;
}

// The larger of two relative errors, ignoring one that is not finite (NaN: not measured).
double largerFinite(double a, double b) {
    if (!std::isfinite(a)) return std::isfinite(b) ? b : NAN;
    return std::isfinite(b) ? std::max(a, b) : a;
}

// c4(n) = sqrt(2 / (n - 1)) Gamma(n / 2) / Gamma((n - 1) / 2): E[s] / sigma for n normal values.
double c4(int n) {
    const double k = static_cast<double>(n);
    return std::sqrt(2.0 / (k - 1.0)) *
           std::exp(std::lgamma(k / 2.0) - std::lgamma((k - 1.0) / 2.0));
}

// The relative error of the mean of one observable to plan on: its runs' combined error times the
// safety factor, or the scatter of two or more runs over c4(n), whichever is larger (NaN if a run
// has no error and there is no scatter).
struct PlannedError {
    double rel = NAN;
    bool from_scatter = false;
};
PlannedError plannedError(const std::vector<ValueError>& runs, double safety) {
    const MeanOfRuns m = meanOfRuns(runs);
    PlannedError p;
    p.rel = std::abs(m.propagated / m.mean) * safety;
    if (runs.size() >= 2) {
        const double scatter = std::abs(m.scatter / m.mean) / c4(static_cast<int>(runs.size()));
        if (!(p.rel >= scatter)) p = {scatter, true};
    }
    return p;
}

// Runs in all so that the planned error falls to the target under 1/sqrt(runs), and at least one
// more when an error is missing, so that a scatter can be seen. Counted in double and clamped
// before the cast: a mean near zero gives a huge ratio.
int runsNeeded(int runs, double rel, bool missing_error, const TopUpOptions& o) {
    double needed = runs + 1.0;
    if (std::isfinite(rel)) {
        const double ratio = rel / o.target;
        needed = std::max(needed, std::ceil(runs * ratio * ratio - 1e-9));
    }
    if (missing_error) needed = std::max(needed, std::max(2.0, runs + 1.0));
    return static_cast<int>(std::min(needed, 1e6));
}

} // namespace

TopUpPlan planTopUp(const std::vector<ResultRecord>& all_records,
                    const std::vector<ListedTask>& tasks, const TopUpOptions& o) {
    // One task in several campaigns or databases (a copy of one given with it) is one run.
    std::vector<ResultRecord> records;
    std::set<std::string> seen;
    for (const ResultRecord& r : all_records)
        if (r.task_hash.empty() || seen.insert(r.task_hash).second) records.push_back(r);
    if (!(o.target > 0.0 && o.target < 1.0))
        throwInvalid("target: a relative error in (0, 1) is needed, got " + numberText(o.target));
    if (!(o.safety >= 1.0 && std::isfinite(o.safety)))
        throwInvalid("safety: a factor >= 1 is needed, got " + numberText(o.safety));
    if (o.max_new_runs < 1)
        throwInvalid("max-new: at least 1 new run per point, got " +
                     std::to_string(o.max_new_runs));

    std::vector<ModelTable> tables;
    for (ModelTable& t : buildModelTables(records))
        if (!t.points.empty() && (o.law.empty() || t.model.law == o.law))
            tables.push_back(std::move(t));
    if (tables.empty())
        throwInvalid(o.law.empty() ? std::string("no constant-volume results to top up")
                                   : "no constant-volume results of law '" + o.law + "'");
    if (tables.size() > 1) {
        std::string names;
        bool one_law = true;
        for (const ModelTable& t : tables) {
            names += (names.empty() ? "" : "; ") + describe(t.model);
            one_law = one_law && t.model.law == tables.front().model.law;
        }
        // --law cannot tell models of one law apart (another N, eta or dt).
        throwInvalid("the results hold " + std::to_string(tables.size()) + " models (" + names +
                     (one_law ? "): give only the databases of one, or one campaign with --campaign"
                              : "): choose one with --law, or one campaign with --campaign"));
    }
    const ModelTable& table = tables.front();

    TopUpPlan plan;
    plan.model = table.model;
    plan.points_checked = table.points.size();
    std::set<std::pair<double, double>> protocols;
    for (const StatePoint& p : table.points) {
        const double sigma_rel = std::abs(p.sigma.error / p.sigma.value);
        const double pi_rel = std::abs(p.pi.error / p.pi.value);
        const bool missing_error = !std::isfinite(sigma_rel) || !std::isfinite(pi_rel);
        std::vector<ValueError> sigmas, pis;
        std::vector<const ResultRecord*> mine;
        for (const ResultRecord& r : records)
            if (!r.constant_pressure && sameModel(r, table.model) && sameGridValue(r.nu, p.nu) &&
                sameGridValue(r.gamma, p.gamma)) {
                mine.push_back(&r);
                sigmas.push_back(r.sigma);
                pis.push_back(r.pi);
            }
        const PlannedError ps = plannedError(sigmas, o.safety), pp = plannedError(pis, o.safety);
        const double rel = largerFinite(ps.rel, pp.rel);
        if (!missing_error && rel <= o.target) continue;
        TopUpPoint t;
        t.nu = p.nu, t.gamma = p.gamma, t.sigma_rel = sigma_rel, t.pi_rel = pi_rel;
        t.runs = p.runs;
        t.planned_rel = rel;
        t.planned_on_scatter =
            (std::isfinite(ps.rel) && ps.rel == rel) ? ps.from_scatter : pp.from_scatter;
        t.runs_needed = runsNeeded(p.runs, rel, missing_error, o);
        std::set<std::uint64_t> used;
        for (const ResultRecord* r : mine) {
            used.insert(static_cast<std::uint64_t>(r->seed));
            protocols.emplace(r->equilibrate_strain, r->production_strain);
        }
        for (const ListedTask& q : tasks)
            if (!q.constant_pressure && sameModel(q, table.model) && sameGridValue(q.nu, p.nu) &&
                sameGridValue(q.gamma, p.gamma)) {
                used.insert(static_cast<std::uint64_t>(q.seed));
                t.queued += q.in_campaign &&
                            (q.status == TaskStatus::Pending || q.status == TaskStatus::Running);
            }
        const int add = std::clamp(t.runs_needed - t.runs - t.queued, 0, o.max_new_runs);
        for (std::uint64_t seed = 1; static_cast<int>(t.new_seeds.size()) < add; ++seed)
            if (!used.count(seed)) t.new_seeds.push_back(seed);
        plan.points.push_back(std::move(t));
    }
    if (protocols.size() > 1) {
        std::string list;
        for (const auto& [e, q] : protocols)
            list += (list.empty() ? "" : ", ") + strains(e, q);
        throwInvalid("the state points to top up were run with different strains (equilibrate + "
                     "production: " +
                     list + "): choose one campaign with --campaign");
    }
    if (!protocols.empty()) {
        plan.equilibrate_strain = protocols.begin()->first;
        plan.production_strain = protocols.begin()->second;
    }
    // In whole steps, as the tasks' own cost is (sweep/TaskIdentity's taskCost): N times the
    // steps of equilibration and production.
    for (const TopUpPoint& p : plan.points) {
        SimulationConfig c;
        c.n = static_cast<std::size_t>(plan.model.n);
        c.dt = plan.model.dt;
        c.shear_rate = p.gamma;
        c.equilibrate_strain = plan.equilibrate_strain;
        c.production_strain = plan.production_strain;
        plan.cost += static_cast<double>(p.new_seeds.size()) * static_cast<double>(c.n) *
                     static_cast<double>(equilibrationSteps(c) + productionSteps(c));
    }
    return plan;
}

} // namespace jamsweep::analysis
