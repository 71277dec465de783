#pragma once
// A campaign against its database: registers the campaign and its tasks (a task already known
// from another campaign is shared, not duplicated), returns the tasks of an interrupted process to
// pending, retries failed ones up to the limit, and runs what is open.
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "store/ResultStore.hpp"
#include "sweep/Campaign.hpp"
#include "sweep/Scheduler.hpp"

namespace jamsweep {

// <campaign name>.sqlite next to the campaign file.
std::filesystem::path defaultDatabasePath(const Campaign& c);

struct PreparedCampaign {
    std::int64_t campaign_id = 0;
    std::vector<TaskRow> open; // pending after the resets, to run now
    std::size_t total = 0, done = 0, failed = 0, interrupted_reset = 0, retried = 0;
    std::size_t checkpointed = 0; // open tasks whose run file's checkpoint they continue from
    std::size_t unlinked = 0;     // tasks of an earlier version of the file that it no longer has
    // The tasks counted in failed. Another campaign of the database with a larger max_attempts
    // may still retry one of them in the same run.
    std::vector<std::int64_t> failed_ids;
};

PreparedCampaign prepareCampaign(ResultStore& store, const Campaign& campaign);
std::vector<TaskSpec> campaignTaskSpecs(const Campaign& campaign);

} // namespace jamsweep
