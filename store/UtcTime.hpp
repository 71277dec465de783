#pragma once
// The current time in UTC, formatted by strftime: the timestamps of database rows, reports and
// written campaign files.
#include <ctime>
#include <string>

namespace jamsweep {

inline std::string utcNow(const char* format = "%Y-%m-%dT%H:%M:%SZ") {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, format, &tm);
    return buf;
}

} // namespace jamsweep
