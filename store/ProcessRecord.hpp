#pragma once
// A run/resume process's row in the database's `processes` table (schema 3): opened when the
// process starts, its last_seen_at advanced by beat() while it runs, closed with an outcome when
// it ends. A process that is killed leaves its row open, and its last heartbeat is then its end
// to within the heartbeat interval; the next process closes it (ended_at = last_seen_at, outcome
// NULL). `jamsweep status` adds the rows up into the campaign's wall time. Only for a store opened
// for writing, whose process lock makes this process the only writer.
#include <chrono>
#include <cstdint>
#include <string>

#include "store/ResultStore.hpp"

namespace jamsweep {

enum class ProcessOutcome { Finished, Interrupted, Failed };
std::string_view processOutcomeName(ProcessOutcome o);

struct ProcessInfo {
    std::string host = "unknown", code_version = "unknown";
    std::int64_t pid = 0;
    int threads = 1;     // task threads (per rank under MPI)
    std::string command; // what ran, e.g. "run campaigns/x.toml --threads 2"
    std::string machine; // e.g. "Intel(R) Xeon(R) Processor @ 2.00GHz, 2 CPUs"; empty: unknown
};

class ProcessRecord {
public:
    // Closes the rows of killed processes and inserts this one's. A database older than schema 3
    // cannot hold it: nothing is written then (the store migrates a database it opens for
    // writing, so that is only a read-only store).
    ProcessRecord(ResultStore& store, const ProcessInfo& info, double heartbeat_s = 60.0);
    ProcessRecord(const ProcessRecord&) = delete;
    ProcessRecord& operator=(const ProcessRecord&) = delete;
    // An unfinished record (an exception unwound past it) is closed as failed; never throws.
    ~ProcessRecord();

    // Advances last_seen_at, at most once per heartbeat interval.
    void beat();
    // The task slots, once known: an MPI job learns them from its workers' hellos.
    void setThreads(int threads);
    void finish(ProcessOutcome outcome);
    std::int64_t id() const noexcept { return m_id; }

private:
    ResultStore& m_store;
    std::int64_t m_id = 0;
    double m_heartbeat_s;
    std::chrono::steady_clock::time_point m_last_beat;
    bool m_open = false;
};

} // namespace jamsweep
