#pragma once
// The `processes` table read back (store/ProcessRecord.hpp writes it): every run/resume process
// of a database, and the wall time they took together.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct ProcessEntry {
    std::string host, code_version, command;
    std::int64_t pid = 0;
    int threads = 0;
    std::string started_at, last_seen_at;
    // ended_at without an outcome: killed (closed by the next process, at its last heartbeat);
    // neither: running now, or killed since the last process.
    std::optional<std::string> ended_at, outcome;
    std::optional<std::string> machine; // from schema 4 on
};

// In start order. Empty for a database older than schema 3, which has no such table.
std::vector<ProcessEntry> listProcesses(ResultStore& store);

// The time during which at least one of the processes ran, in seconds: the union of the intervals
// [started_at, ended_at, or last_seen_at for one that never ended], so processes that ran side by
// side (several campaigns, several databases) count once. Rows with unreadable times are skipped.
double wallTimeSeconds(const std::vector<ProcessEntry>& processes);

} // namespace jamsweep
