// The signal handler's timestamp against the C library's gmtime, over four centuries of seconds.
#include <gtest/gtest.h>

#include <ctime>
#include <random>
#include <string>

#include "cli/SignalSafeUtc.hpp"

namespace {

std::string viaGmtime(std::time_t t) {
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ ", &tm);
    return buf;
}

std::string viaHandler(std::time_t t) {
    char buf[21];
    jamsweep::cli::formatUtcSignalSafe(t, buf);
    return std::string(buf, sizeof buf);
}

} // namespace

TEST(SignalSafeUtc, AgreesWithGmtime) {
    // The epoch, leap days (2000 is one, 1900 and 2100 are not), the ends of years and days.
    for (std::time_t t : {std::time_t{0}, std::time_t{-1}, std::time_t{951782400},
                          std::time_t{951868799}, std::time_t{4107542400}, std::time_t{-2203891200},
                          std::time_t{1797465599}, std::time(nullptr)})
        EXPECT_EQ(viaHandler(t), viaGmtime(t)) << t;
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<long long> any(-2208988800LL, 10413792000LL); // 1900 to 2300
    for (int k = 0; k < 100000; ++k) {
        const auto t = static_cast<std::time_t>(any(rng));
        ASSERT_EQ(viaHandler(t), viaGmtime(t)) << t;
    }
}
