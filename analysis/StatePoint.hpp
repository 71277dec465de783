#pragma once
// One measured state point (a model, nu and Gamma) with every seed and campaign that reached it
// combined, and the series of state points of one model.
#include <limits>
#include <string>
#include <vector>

#include "store/ResultReader.hpp"

namespace jamsweep::analysis {

// What the analysis treats as one physical model: results of different (law, n, eta, dt) are never
// mixed.
struct ModelKey {
    std::string law;
    std::int64_t n = 0;
    double eta = 0.0, dt = 0.0;
    auto operator<=>(const ModelKey&) const = default;
};

std::string describe(const ModelKey& m); // "linear, N = 1728, eta = 1, dt = 0.05"

struct StatePoint {
    double nu = 0.0, gamma = 0.0;
    ValueError sigma, pi, temperature, coordination, dissipation;
    // Correlation of the errors of Sigma and Pi: that of the propagated errors, sum_i rho_i
    // e_sigma,i e_pi,i / (sqrt(sum e_sigma,i^2) sqrt(sum e_pi,i^2)); NaN unless every run has one.
    double sigma_pi_corr = std::numeric_limits<double>::quiet_NaN();
    int runs = 0;        // seeds (and campaigns) combined
    double strain = 0.0; // production strain summed over the runs
    // Runs whose blocking errors did not meet the plateau criterion (their errors are lower
    // bounds; docs/analysis.md has how small they were measured to be).
    int unconverged_runs = 0;
};

// A direct constant-pressure measurement: nu is an outcome.
struct DirectPoint {
    double pi_target = 0.0, gamma = 0.0;
    ValueError nu, sigma, pi;
    double sigma_pi_corr = std::numeric_limits<double>::quiet_NaN(); // as StatePoint's
    int runs = 0;
    double strain = 0.0;
    // sigma/p = Sigma / Pi and I = Gamma / sqrt(Pi) from the measured Pi (errors first order,
    // with the correlation of Sigma and Pi; treated as independent where it is unknown).
    ValueError friction() const;
    ValueError inertial() const;
};

struct ModelTable {
    ModelKey model;
    std::vector<std::string> campaigns;
    std::vector<StatePoint> points;  // constant volume, sorted by nu, then gamma
    std::vector<DirectPoint> direct; // constant pressure, sorted by pi_target, then gamma
    std::vector<double> nus() const;
    std::vector<double> gammas() const;
    // The points at this nu, sorted by gamma (nu compared to 1e-9 relative).
    std::vector<StatePoint> atNu(double nu) const;
    std::vector<StatePoint> atGamma(double gamma) const;
};

// Groups records by model, counting a task that appears more than once (linked to several
// campaigns, or read from a database named twice) once (constant-volume and constant-pressure
// results of one model land in one table) and combines repeated runs of a state point: the mean
// over runs, and as its error the larger of the propagated blocking errors and (with two or more
// runs) the standard error from the run-to-run scatter, so that optimistic blocking errors cannot
// shrink the bar below what the runs themselves show.
std::vector<ModelTable> buildModelTables(const std::vector<ResultRecord>& records);

bool sameGridValue(double a, double b);

// The mean of a point's runs and the two estimates of its error: `propagated`, sqrt(sum e_i^2) / n
// from the runs' own errors (NaN if any lacks one), and `scatter`, the standard error from their
// spread, s / sqrt(n) (NaN for one run). A StatePoint takes the larger; `topup` weighs them apart.
struct MeanOfRuns {
    double mean = 0.0;
    double propagated = std::numeric_limits<double>::quiet_NaN();
    double scatter = std::numeric_limits<double>::quiet_NaN();
};
MeanOfRuns meanOfRuns(const std::vector<ValueError>& runs);

} // namespace jamsweep::analysis
