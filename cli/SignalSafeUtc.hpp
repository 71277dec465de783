#pragma once
// The UTC time as a log line's prefix, written from a signal handler.
#include <ctime>

namespace jamsweep::cli {

// "YYYY-MM-DDTHH:MM:SSZ " into out (21 characters), from time() and arithmetic alone: gmtime and
// strftime are not async-signal-safe. Days to the civil date as in Hinnant's chrono algorithms.
inline void formatUtcSignalSafe(std::time_t t, char* out) {
    const long long secs = static_cast<long long>(t);
    long long days = secs / 86400, rest = secs % 86400;
    if (rest < 0) rest += 86400, --days;
    days += 719468;
    const long long era = (days >= 0 ? days : days - 146096) / 146097;
    const long long doe = days - era * 146097;
    const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const long long mp = (5 * doy + 2) / 153;
    const long long day = doy - (153 * mp + 2) / 5 + 1;
    const long long month = mp < 10 ? mp + 3 : mp - 9;
    const long long year = yoe + era * 400 + (month <= 2 ? 1 : 0);
    auto put = [&out](long long v, int width) {
        for (int k = width - 1; k >= 0; --k, v /= 10)
            out[k] = static_cast<char>('0' + v % 10);
        out += width;
    };
    put(year, 4), *out++ = '-', put(month, 2), *out++ = '-', put(day, 2), *out++ = 'T';
    put(rest / 3600, 2), *out++ = ':', put(rest / 60 % 60, 2), *out++ = ':', put(rest % 60, 2);
    *out++ = 'Z', *out++ = ' ';
}

} // namespace jamsweep::cli
