#include "store/ProcessLog.hpp"

#include <algorithm>
#include <utility>

#include "store/UtcTime.hpp"

namespace jamsweep {

std::vector<ProcessEntry> listProcesses(ResultStore& store) {
    std::vector<ProcessEntry> out;
    if (store.schemaVersion() < 3) return out;
    auto st = store.database().prepare(
        std::string("SELECT host, code_version, command, pid, threads, started_at, last_seen_at, "
                    "ended_at, outcome, ") +
        (store.schemaVersion() >= 4 ? "machine" : "NULL") +
        " FROM processes ORDER BY started_at, id");
    while (st.step()) {
        ProcessEntry e;
        e.host = st.getText(0);
        e.code_version = st.getText(1);
        e.command = st.getText(2);
        e.pid = st.getInt(3);
        e.threads = static_cast<int>(st.getInt(4));
        e.started_at = st.getText(5);
        e.last_seen_at = st.getText(6);
        if (!st.isNull(7)) e.ended_at = st.getText(7);
        if (!st.isNull(8)) e.outcome = st.getText(8);
        if (!st.isNull(9)) e.machine = st.getText(9);
        out.push_back(std::move(e));
    }
    return out;
}

double wallTimeSeconds(const std::vector<ProcessEntry>& processes) {
    std::vector<std::pair<std::int64_t, std::int64_t>> spans;
    for (const ProcessEntry& p : processes) {
        const auto start = parseUtc(p.started_at);
        const auto end = parseUtc(p.ended_at ? *p.ended_at : p.last_seen_at);
        if (start && end && *end >= *start) spans.emplace_back(*start, *end);
    }
    std::sort(spans.begin(), spans.end());
    double total = 0.0;
    std::int64_t from = 0, to = 0;
    bool open = false;
    for (const auto& [s, e] : spans) {
        if (open && s <= to) {
            to = std::max(to, e);
            continue;
        }
        if (open) total += static_cast<double>(to - from);
        from = s, to = e, open = true;
    }
    if (open) total += static_cast<double>(to - from);
    return total;
}

} // namespace jamsweep
