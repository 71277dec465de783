#pragma once
// The database a read-only command works on: --db, a database path, or the default database of a
// campaign file (<name>.sqlite beside it).
#include <filesystem>
#include <string>

#include "engine/Error.hpp"
#include "sweep/CampaignRun.hpp"

namespace jamsweep::cli {

inline std::filesystem::path resolveDatabase(const std::string& target, const std::string& db) {
    if (!db.empty()) return db;
    if (target.empty()) throwInvalid("give a campaign file or a database (or --db)");
    if (target.size() > 5 && target.compare(target.size() - 5, 5, ".toml") == 0)
        return defaultDatabasePath(loadCampaign(target));
    return target;
}

} // namespace jamsweep::cli
