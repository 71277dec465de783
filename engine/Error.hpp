#pragma once
// The one exception type of jamsweep. Every library layer throws it; only the CLI catches it and
// turns it into a one-line message and an exit code.
#include <stdexcept>
#include <string>

namespace jamsweep {

enum class ErrorCode {
    InvalidInput = 2, // bad argument or campaign value: nothing was run
    RunFailed = 3,    // a simulation blew up (NaN, escaped particle): never averaged
    Storage = 4,      // database or file trouble
    Internal = 1,     // a broken invariant
};

class Error : public std::runtime_error {
public:
    Error(ErrorCode code, const std::string& message, int detail = 0)
        : std::runtime_error(message), m_code(code), m_detail(detail) {}
    ErrorCode code() const noexcept { return m_code; }
    // The underlying library's own code where there is one (SQLite's extended result code).
    int detail() const noexcept { return m_detail; }
    int exitCode() const noexcept { return static_cast<int>(m_code); }

private:
    ErrorCode m_code;
    int m_detail;
};

[[noreturn]] inline void throwInvalid(const std::string& message) {
    throw Error(ErrorCode::InvalidInput, message);
}

} // namespace jamsweep
