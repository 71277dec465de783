#pragma once
// A line of run's own output: in a log (nohup, a batch job: not a terminal) it starts with its UTC
// time, as the sweep's progress lines do, since a log is read hours later.
#include <unistd.h>

#include <cstdarg>
#include <cstdio>

#include "store/UtcTime.hpp"

namespace jamsweep::cli {

[[gnu::format(printf, 2, 3)]] inline void logLine(std::FILE* out, const char* format, ...) {
    if (!::isatty(::fileno(out))) std::fprintf(out, "%s ", utcNow().c_str());
    va_list args;
    va_start(args, format);
    std::vfprintf(out, format, args);
    va_end(args);
}

} // namespace jamsweep::cli
