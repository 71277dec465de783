#pragma once
// Finished results as the analysis layer sees them: one record per (campaign, task) from the
// `results` view (docs/schema.md). Reading never changes the database.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct ValueError {
    double value = 0.0;
    double error = 0.0; // standard error; NaN when the store holds none
};

struct ResultRecord {
    std::string campaign, law;
    std::string task_hash; // one task can appear in several campaigns (and databases)
    std::int64_t n = 0;
    double eta = 0.0, dt = 0.0;
    double nu = 0.0, gamma = 0.0;
    std::int64_t seed = 0;
    ValueError sigma, pi, temperature, coordination, dissipation;
    double strain = 0.0; // production strain averaged over
    // The task's protocol: strain sheared before averaging, and the production strain asked for.
    double equilibrate_strain = 0.0, production_strain = 0.0;
    bool errors_converged = false;
    // Constant pressure: nu is the measured mean and nu_err its error; pi_target the barostat's.
    bool constant_pressure = false;
    double pi_target = 0.0;
    double nu_err = 0.0;
    // Correlation coefficient of the errors of Sigma and Pi; NaN when the store has none (schema
    // 5 and older, or a run continued from a checkpoint without it).
    double sigma_pi_corr = std::numeric_limits<double>::quiet_NaN();
};

// Every finished result, or those of one campaign (an unknown campaign name is an error naming the
// campaigns the database holds).
std::vector<ResultRecord> readResults(ResultStore& store, const std::string& campaign = {});

// The same over several databases, each opened read-only: the campaign must be in at least one of
// them (an unknown name is an error naming those they hold). Refuses an empty list.
std::vector<ResultRecord> readResults(const std::vector<std::filesystem::path>& databases,
                                      const std::string& campaign = {});

// The databases, each once (compared by canonical path), in the order given.
std::vector<std::filesystem::path>
distinctDatabases(const std::vector<std::filesystem::path>& databases);

} // namespace jamsweep
