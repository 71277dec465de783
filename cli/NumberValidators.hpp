#pragma once
// Validators for numeric options with a one-line message that says what was wanted. CLI11's own
// PositiveNumber prints its range as "0.000000 to" the largest double in full, 300 digits.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace jamsweep::cli {

inline CLI::Validator positiveNumber() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0))
                return "must be a positive number, got " + s;
            return "";
        },
        "POSITIVE");
}

// A whole number >= 1 (a seed, a count): "-1" must not wrap round to 2^64 - 1.
inline CLI::Validator positiveInteger() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(s.c_str(), &end, 10);
            if (end == s.c_str() || *end != '\0' || errno == ERANGE || v < 1)
                return "must be a whole number >= 1, got " + s;
            return "";
        },
        "INTEGER >= 1");
}

} // namespace jamsweep::cli
