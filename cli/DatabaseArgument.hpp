#pragma once
// The database a read-only command works on: --db, a database path, or the default database of a
// campaign file (<name>.sqlite beside it).
#include <filesystem>
#include <string>

#include "engine/Error.hpp"
#include "sweep/CampaignRun.hpp"

namespace jamsweep::cli {

inline bool isCampaignFile(const std::string& target) {
    return target.size() > 5 && target.compare(target.size() - 5, 5, ".toml") == 0;
}

inline std::filesystem::path resolveDatabase(const std::string& target, const std::string& db) {
    if (!db.empty()) return db;
    if (target.empty()) throwInvalid("give a campaign file or a database (or --db)");
    if (isCampaignFile(target)) return defaultDatabasePath(loadCampaign(target));
    return target;
}

} // namespace jamsweep::cli
