#pragma once
// The current time in UTC, formatted by strftime: the timestamps of database rows, reports and
// written campaign files; and those timestamps read back.
#include <cstdint>
#include <ctime>
#include <optional>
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

// Seconds since the epoch of a "YYYY-MM-DDTHH:MM:SSZ" timestamp; nullopt for anything else.
inline std::optional<std::int64_t> parseUtc(const std::string& text) {
    std::tm tm{};
    const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm);
    if (end == nullptr || *end != '\0') return std::nullopt;
    return static_cast<std::int64_t>(timegm(&tm));
}

} // namespace jamsweep
