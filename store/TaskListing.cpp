#include "store/TaskListing.hpp"

#include <map>

#include "store/ResultReader.hpp"

namespace jamsweep {

namespace {

// Done outranks running, running outranks pending and failed: what the task will still bring.
int rank(TaskStatus s) {
    return s == TaskStatus::Done      ? 3
           : s == TaskStatus::Running ? 2
           : s == TaskStatus::Pending ? 1
                                      : 0;
}

} // namespace

std::vector<ListedTask> listTasks(const std::vector<std::filesystem::path>& databases) {
    std::vector<ListedTask> out;
    std::map<std::string, std::size_t> index_of;
    for (const std::filesystem::path& db : distinctDatabases(databases)) {
        ResultStore store = ResultStore::openForReading(db);
        // A v1 database has no ensemble column: all its tasks are constant volume.
        const std::string ensemble = store.schemaVersion() >= 2 ? "ensemble" : "'constant-volume'";
        auto st = store.database().prepare(
            "SELECT hash, law, n, eta, dt, " + ensemble +
            ", nu, gamma, seed, status, id IN (SELECT task_id FROM campaign_tasks) FROM tasks "
            "ORDER BY id");
        while (st.step()) {
            ListedTask t;
            t.hash = st.getText(0);
            t.law = st.getText(1);
            t.n = st.getInt(2);
            t.eta = st.getDouble(3);
            t.dt = st.getDouble(4);
            t.constant_pressure = st.getText(5) == "constant-pressure";
            t.nu = st.getDouble(6);
            t.gamma = st.getDouble(7);
            t.seed = st.getInt(8);
            t.status = parseStatus(st.getText(9));
            t.in_campaign = st.getInt(10) != 0;
            const auto [it, inserted] = index_of.emplace(t.hash, out.size());
            if (inserted) {
                out.push_back(std::move(t));
                continue;
            }
            ListedTask& seen = out[it->second];
            if (rank(t.status) > rank(seen.status)) seen.status = t.status;
            seen.in_campaign = seen.in_campaign || t.in_campaign;
        }
    }
    return out;
}

} // namespace jamsweep
