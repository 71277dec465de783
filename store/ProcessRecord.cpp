#include "store/ProcessRecord.hpp"
#include "store/Transaction.hpp"

#include "store/UtcTime.hpp"

namespace jamsweep {

std::string_view processOutcomeName(ProcessOutcome o) {
    switch (o) {
    case ProcessOutcome::Finished:
        return "finished";
    case ProcessOutcome::Interrupted:
        return "interrupted";
    case ProcessOutcome::Failed:
        return "failed";
    }
    return "?";
}

ProcessRecord::ProcessRecord(ResultStore& store, const ProcessInfo& info, double heartbeat_s)
    : m_store(store), m_heartbeat_s(heartbeat_s), m_last_beat(std::chrono::steady_clock::now()) {
    // A store opened for writing is migrated to the current schema; an older one is read-only.
    if (store.schemaVersion() < kSchemaVersion) return;
    // A row still open was left by a process that was killed: this one holds the database's lock,
    // so none other is running. Its last heartbeat becomes its end; its outcome stays NULL.
    sql::Transaction tx(store.database()); // both or neither
    store.database().exec("UPDATE processes SET ended_at = last_seen_at WHERE ended_at IS NULL");
    const std::string now = utcNow();
    auto ins = store.database().prepare(
        "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
        "last_seen_at, machine) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    ins.bind(1, info.host).bind(2, info.pid).bind(3, info.code_version);
    ins.bind(4, static_cast<std::int64_t>(info.threads)).bind(5, info.command);
    ins.bind(6, now).bind(7, now);
    if (info.machine.empty())
        ins.bindNull(8);
    else
        ins.bind(8, info.machine);
    ins.run();
    m_id = store.database().lastInsertRowid();
    tx.commit();
    m_open = true;
}

ProcessRecord::~ProcessRecord() {
    if (!m_open) return;
    try {
        finish(ProcessOutcome::Failed);
    } catch (...) {
        // The database refused: the row keeps its last heartbeat, as for a killed process.
    }
}

void ProcessRecord::beat() {
    if (!m_open) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - m_last_beat).count() < m_heartbeat_s) return;
    m_last_beat = now;
    auto up = m_store.database().prepare("UPDATE processes SET last_seen_at = ? WHERE id = ?");
    up.bind(1, utcNow()).bind(2, m_id).run();
}

void ProcessRecord::setThreads(int threads) {
    if (!m_open) return;
    auto up = m_store.database().prepare("UPDATE processes SET threads = ? WHERE id = ?");
    up.bind(1, static_cast<std::int64_t>(threads)).bind(2, m_id).run();
}

void ProcessRecord::finish(ProcessOutcome outcome) {
    if (!m_open) return;
    m_open = false;
    const std::string now = utcNow();
    auto up = m_store.database().prepare(
        "UPDATE processes SET last_seen_at = ?, ended_at = ?, outcome = ? WHERE id = ?");
    up.bind(1, now).bind(2, now).bind(3, std::string(processOutcomeName(outcome))).bind(4, m_id);
    up.run();
}

} // namespace jamsweep
