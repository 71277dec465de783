#include "store/ResultQuery.hpp"

namespace jamsweep {

sql::Statement selectResults(ResultStore& store, const ResultFilter& filter) {
    std::string where;
    auto add = [&](const std::string& clause) {
        where += (where.empty() ? " WHERE " : " AND ") + clause;
    };
    if (!filter.campaign.empty()) add("campaign = ?1");
    if (!filter.law.empty()) add("law = ?2");
    if (filter.nu_min) add("nu >= ?3");
    if (filter.nu_max) add("nu <= ?4");
    if (filter.gamma_min) add("gamma >= ?5");
    if (filter.gamma_max) add("gamma <= ?6");
    auto st = store.database().prepare(
        "SELECT campaign, law, n, eta, dt, nu, gamma, seed, sigma, sigma_err, pi, pi_err, "
        "temperature, temperature_err, coordination, coordination_err, strain, inertial_number, "
        "friction, ensemble, pi_target, nu_err, inertial_number_err, friction_err, " +
        std::string(store.schemaVersion() >= 6 ? "sigma_pi_corr" : "NULL AS sigma_pi_corr") +
        ", task_hash FROM results" + where + " ORDER BY campaign, law, nu, gamma, seed");
    if (!filter.campaign.empty()) st.bind(1, filter.campaign);
    if (!filter.law.empty()) st.bind(2, filter.law);
    if (filter.nu_min) st.bind(3, *filter.nu_min);
    if (filter.nu_max) st.bind(4, *filter.nu_max);
    if (filter.gamma_min) st.bind(5, *filter.gamma_min);
    if (filter.gamma_max) st.bind(6, *filter.gamma_max);
    return st;
}

} // namespace jamsweep
