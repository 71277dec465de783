#include "store/ResultReader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jamsweep {

namespace {

ValueError valueError(sql::Statement& st, int col) {
    ValueError v;
    v.value = st.getDouble(col);
    v.error = st.isNull(col + 1) ? std::numeric_limits<double>::quiet_NaN() : st.getDouble(col + 1);
    return v;
}

} // namespace

namespace {

std::vector<std::string> campaignNames(ResultStore& store) {
    std::vector<std::string> names;
    for (const StoredCampaign& c : store.campaigns())
        names.push_back(c.name);
    return names;
}

[[noreturn]] void unknownCampaign(const std::string& campaign, const std::string& where,
                                  const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& n : names)
        list += (list.empty() ? "" : ", ") + n;
    throw Error(ErrorCode::InvalidInput, "campaign: no campaign '" + campaign + "' in " + where +
                                             " (it holds: " + (list.empty() ? "none" : list) + ")");
}

std::vector<ResultRecord> query(ResultStore& store, const std::string& campaign);

} // namespace

std::vector<std::filesystem::path>
distinctDatabases(const std::vector<std::filesystem::path>& databases) {
    std::vector<std::filesystem::path> out, seen;
    for (const std::filesystem::path& db : databases) {
        std::error_code ec;
        const std::filesystem::path canonical = std::filesystem::weakly_canonical(db, ec);
        if (std::find(seen.begin(), seen.end(), ec ? db : canonical) != seen.end()) continue;
        seen.push_back(ec ? db : canonical);
        out.push_back(db);
    }
    return out;
}

std::vector<ResultRecord> readResults(ResultStore& store, const std::string& campaign) {
    if (!campaign.empty()) {
        const auto names = campaignNames(store);
        if (std::find(names.begin(), names.end(), campaign) == names.end())
            unknownCampaign(campaign, store.path().string(), names);
    }
    return query(store, campaign);
}

std::vector<ResultRecord> readResults(const std::vector<std::filesystem::path>& databases,
                                      const std::string& campaign) {
    if (databases.empty()) throw Error(ErrorCode::InvalidInput, "db: give a database");
    std::vector<ResultRecord> out;
    std::vector<std::string> all_names;
    bool found = campaign.empty();
    for (const std::filesystem::path& db :
         distinctDatabases(databases)) { // one named twice is read once
        ResultStore store = ResultStore::openForReading(db);
        const auto names = campaignNames(store);
        all_names.insert(all_names.end(), names.begin(), names.end());
        if (!campaign.empty() && std::find(names.begin(), names.end(), campaign) == names.end())
            continue;
        found = true;
        const auto part = query(store, campaign);
        out.insert(out.end(), part.begin(), part.end());
    }
    if (!found)
        unknownCampaign(campaign, databases.size() == 1 ? databases[0].string() : "the databases",
                        all_names);
    return out;
}

namespace {

std::vector<ResultRecord> query(ResultStore& store, const std::string& campaign) {
    auto st = store.database().prepare(
        "SELECT campaign, law, n, eta, dt, nu, gamma, seed, sigma, sigma_err, pi, pi_err, "
        "temperature, temperature_err, coordination, coordination_err, dissipation, "
        "dissipation_err, strain, errors_converged, ensemble, pi_target, nu_err, task_hash, "
        "equilibrate_strain, production_strain, " +
        std::string(store.schemaVersion() >= 6 ? "sigma_pi_corr" : "NULL") + " FROM results" +
        std::string(campaign.empty() ? "" : " WHERE campaign = ?1") +
        " ORDER BY campaign, law, n, eta, dt, ensemble, pi_target, nu, gamma, seed");
    if (!campaign.empty()) st.bind(1, campaign);
    std::vector<ResultRecord> out;
    while (st.step()) {
        ResultRecord r;
        r.campaign = st.getText(0);
        r.law = st.getText(1);
        r.n = st.getInt(2);
        r.eta = st.getDouble(3);
        r.dt = st.getDouble(4);
        r.nu = st.getDouble(5);
        r.gamma = st.getDouble(6);
        r.seed = st.getInt(7);
        r.sigma = valueError(st, 8);
        r.pi = valueError(st, 10);
        r.temperature = valueError(st, 12);
        r.coordination = valueError(st, 14);
        r.dissipation = valueError(st, 16);
        r.strain = st.getDouble(18);
        r.errors_converged = st.getInt(19) != 0;
        r.constant_pressure = st.getText(20) == "constant-pressure";
        if (!st.isNull(21)) r.pi_target = st.getDouble(21);
        r.task_hash = st.getText(23);
        r.equilibrate_strain = st.getDouble(24);
        r.production_strain = st.getDouble(25);
        r.nu_err = st.isNull(22) ? std::numeric_limits<double>::quiet_NaN() : st.getDouble(22);
        if (!st.isNull(26)) r.sigma_pi_corr = st.getDouble(26);
        out.push_back(std::move(r));
    }
    return out;
}

} // namespace

} // namespace jamsweep
