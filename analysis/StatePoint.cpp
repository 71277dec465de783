#include "analysis/StatePoint.hpp"
#include "analysis/ErrorFromVariance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

namespace jamsweep::analysis {

bool sameGridValue(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

std::string describe(const ModelKey& m) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s, N = %lld, eta = %g, dt = %g", m.law.c_str(),
                  static_cast<long long>(m.n), m.eta, m.dt);
    return buf;
}

std::vector<double> ModelTable::nus() const {
    std::vector<double> v;
    for (const StatePoint& p : points)
        if (v.empty() || !sameGridValue(v.back(), p.nu)) v.push_back(p.nu);
    return v;
}

std::vector<double> ModelTable::gammas() const {
    std::vector<double> v;
    for (const StatePoint& p : points)
        v.push_back(p.gamma);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end(), sameGridValue), v.end());
    return v;
}

std::vector<StatePoint> ModelTable::atNu(double nu) const {
    std::vector<StatePoint> v;
    for (const StatePoint& p : points)
        if (sameGridValue(p.nu, nu)) v.push_back(p);
    return v; // points are sorted by nu then gamma
}

std::vector<StatePoint> ModelTable::atGamma(double gamma) const {
    std::vector<StatePoint> v;
    for (const StatePoint& p : points)
        if (sameGridValue(p.gamma, gamma)) v.push_back(p);
    return v;
}

ValueError DirectPoint::friction() const {
    const double f = sigma.value / pi.value;
    const double es = sigma.error / sigma.value, ep = pi.error / pi.value;
    const double rho = std::isfinite(sigma_pi_corr) ? sigma_pi_corr : 0.0;
    return {f, std::abs(f) * errorFromVariance(es * es + ep * ep - 2.0 * rho * es * ep)};
}

ValueError DirectPoint::inertial() const {
    const double i = gamma / std::sqrt(pi.value);
    return {i, i * 0.5 * pi.error / pi.value};
}

namespace {

ValueError combine(const std::vector<ValueError>& runs) {
    const MeanOfRuns m = meanOfRuns(runs);
    double error = m.propagated; // NaN if any run lacks an error
    if (runs.size() >= 2) error = std::isnan(error) ? m.scatter : std::max(error, m.scatter);
    return {m.mean, error};
}

// The correlation of the propagated errors of the mean over runs (see StatePoint).
double combinedCorrelation(const std::vector<const ResultRecord*>& runs) {
    double cov = 0.0, vs = 0.0, vp = 0.0;
    for (const ResultRecord* r : runs) {
        if (!std::isfinite(r->sigma_pi_corr)) return std::numeric_limits<double>::quiet_NaN();
        cov += r->sigma_pi_corr * r->sigma.error * r->pi.error;
        vs += r->sigma.error * r->sigma.error, vp += r->pi.error * r->pi.error;
    }
    const double rho = cov / std::sqrt(vs * vp);
    return std::isfinite(rho) ? rho : std::numeric_limits<double>::quiet_NaN();
}

} // namespace

std::vector<ModelTable> buildModelTables(const std::vector<ResultRecord>& records) {
    // model -> (nu, gamma) -> runs; the grid values are canonical (rounded to 12 digits by the
    // sweep), so exact keys are safe.
    using Runs = std::vector<const ResultRecord*>;
    // model -> (nu or pi_target, gamma) -> runs; grid values are canonical (rounded to 12 digits
    // by the sweep), so exact keys are safe.
    std::map<ModelKey, std::map<std::pair<double, double>, Runs>> by, direct;
    std::map<ModelKey, std::vector<std::string>> campaigns;
    std::set<std::string> seen; // one task in several campaigns or databases is one run
    for (const ResultRecord& r : records) {
        const ModelKey key{r.law, r.n, r.eta, r.dt};
        auto& c = campaigns[key];
        if (std::find(c.begin(), c.end(), r.campaign) == c.end()) c.push_back(r.campaign);
        if (!r.task_hash.empty() && !seen.insert(r.task_hash).second) continue;
        if (r.constant_pressure)
            direct[key][{r.pi_target, r.gamma}].push_back(&r);
        else
            by[key][{r.nu, r.gamma}].push_back(&r);
    }
    for (const auto& [key, points] : direct)
        by[key]; // a model measured only at constant pressure still gets a table
    std::vector<ModelTable> tables;
    for (const auto& [key, points] : by) {
        ModelTable t;
        t.model = key;
        t.campaigns = campaigns[key];
        for (const auto& [nu_gamma, runs] : points) {
            StatePoint p;
            p.nu = nu_gamma.first;
            p.gamma = nu_gamma.second;
            p.runs = static_cast<int>(runs.size());
            auto field = [&](ValueError ResultRecord::*f) {
                std::vector<ValueError> v;
                for (const ResultRecord* r : runs)
                    v.push_back(r->*f);
                return combine(v);
            };
            p.sigma = field(&ResultRecord::sigma);
            p.pi = field(&ResultRecord::pi);
            p.temperature = field(&ResultRecord::temperature);
            p.coordination = field(&ResultRecord::coordination);
            p.dissipation = field(&ResultRecord::dissipation);
            p.sigma_pi_corr = combinedCorrelation(runs);
            for (const ResultRecord* r : runs) {
                p.strain += r->strain;
                p.unconverged_runs += r->errors_converged ? 0 : 1;
            }
            t.points.push_back(p);
        }
        if (direct.count(key))
            for (const auto& [pi_gamma, runs] : direct.at(key)) {
                DirectPoint d;
                d.pi_target = pi_gamma.first;
                d.gamma = pi_gamma.second;
                d.runs = static_cast<int>(runs.size());
                std::vector<ValueError> nu, sigma, pi;
                for (const ResultRecord* r : runs) {
                    nu.push_back({r->nu, r->nu_err});
                    sigma.push_back(r->sigma);
                    pi.push_back(r->pi);
                    d.strain += r->strain;
                }
                d.nu = combine(nu);
                d.sigma = combine(sigma);
                d.pi = combine(pi);
                d.sigma_pi_corr = combinedCorrelation(runs);
                t.direct.push_back(d);
            }
        tables.push_back(std::move(t));
    }
    return tables;
}

MeanOfRuns meanOfRuns(const std::vector<ValueError>& runs) {
    const double n = static_cast<double>(runs.size());
    MeanOfRuns m;
    double err2 = 0.0;
    for (const ValueError& r : runs)
        m.mean += r.value / n, err2 += r.error * r.error;
    m.propagated = std::sqrt(err2) / n;
    if (runs.size() >= 2) {
        double ss = 0.0;
        for (const ValueError& r : runs)
            ss += (r.value - m.mean) * (r.value - m.mean);
        m.scatter = std::sqrt(ss / (n - 1.0) / n);
    }
    return m;
}

} // namespace jamsweep::analysis
