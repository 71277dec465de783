#pragma once
// A path or argument as one shell word, for the commands the CLI tells a user to run next: a path
// with a space or a quote pasted back unquoted would be two arguments, or worse.
#include <string>

namespace jamsweep::cli {

inline std::string shellWord(const std::string& s) {
    bool plain = !s.empty();
    for (char c : s) {
        const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                          (c >= '0' && c <= '9') ||
                          std::string("_./:=@%+,-").find(c) != std::string::npos;
        plain = plain && safe;
    }
    if (plain) return s;
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

} // namespace jamsweep::cli
