#include "store/TaskQueries.hpp"

namespace jamsweep {

namespace {

// The label and value columns of a task's state point (see TaskPoint); `t` prefixes the columns
// ("t." for a table alias). The label is parameter `label` (bindLabel; none in a v1 database).
std::string pointColumns(const ResultStore& store, const std::string& t, int label) {
    if (store.schemaVersion() < 2) return "'nu', " + t + "nu";
    const std::string cp = "CASE WHEN " + t + "ensemble = 'constant-pressure' THEN ";
    return cp + "?" + std::to_string(label) + " ELSE 'nu' END, " + cp + t + "pi_target ELSE " + t +
           "nu END";
}

// Columns first..first+4 of st as written by "law, pointColumns, gamma, seed".
TaskPoint readPoint(sql::Statement& st, int first) {
    TaskPoint p;
    p.law = st.getText(first);
    p.label = st.getText(first + 1);
    p.value = st.getDouble(first + 2);
    p.gamma = st.getDouble(first + 3);
    p.seed = st.getInt(first + 4);
    return p;
}

void bindLabel(const ResultStore& store, sql::Statement& st, int label,
               const std::string& pi_label) {
    if (store.schemaVersion() >= 2) st.bind(label, pi_label);
}

} // namespace

RetriableFailures retriableFailures(ResultStore& store, std::int64_t campaign_id,
                                    int max_attempts) {
    auto st = store.database().prepare(
        "SELECT count(*), total(t.cost), coalesce(max(t.cost), 0) FROM campaign_tasks ct JOIN "
        "tasks t ON t.id = ct.task_id WHERE ct.campaign_id = ? AND t.status = 'failed' AND "
        "t.attempts < ?");
    st.bind(1, campaign_id).bind(2, static_cast<std::int64_t>(max_attempts));
    if (!st.step()) return {};
    return {st.getInt(0), st.getDouble(1), st.getDouble(2)};
}

std::optional<RunFileTask> taskOfRunFile(ResultStore& store, const std::string& run_file,
                                         const std::string& pi_label) {
    auto st =
        store.database().prepare("SELECT law, " + pointColumns(store, "", 2) +
                                 ", gamma, seed, key, n, cost FROM tasks WHERE run_file = ?1");
    st.bind(1, run_file);
    bindLabel(store, st, 2, pi_label);
    if (!st.step()) return std::nullopt;
    RunFileTask t;
    t.point = readPoint(st, 0);
    t.key = st.getText(5);
    t.n = st.getInt(6);
    t.cost = st.getDouble(7);
    return t;
}

std::vector<FailedTask> failedTasks(ResultStore& store, int limit, const std::string& pi_label) {
    auto st = store.database().prepare(
        "SELECT t.law, " + pointColumns(store, "t.", 1) +
        ", t.gamma, t.seed, t.error FROM tasks t WHERE t.error IS NOT NULL AND "
        "t.status = 'failed' ORDER BY t.id LIMIT " +
        std::to_string(limit));
    bindLabel(store, st, 1, pi_label);
    std::vector<FailedTask> out;
    while (st.step())
        out.push_back({readPoint(st, 0), st.getText(5)});
    return out;
}

std::int64_t doneTaskCount(ResultStore& store) {
    return store.database().queryInt("SELECT count(*) FROM tasks WHERE status = 'done'");
}

std::set<std::string> doneTaskKeys(ResultStore& store) {
    auto st = store.database().prepare("SELECT key FROM tasks WHERE status = 'done'");
    std::set<std::string> out;
    while (st.step())
        out.insert(st.getText(0));
    return out;
}

} // namespace jamsweep
