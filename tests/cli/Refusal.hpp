#pragma once
// What the guide asks of bad input, as one check: the exit code, one line, and the words that
// name what is wrong. A failure shows all the output.
#include <gtest/gtest.h>

#include <string>

#include "RunBinary.hpp"

namespace jamsweep::test {

inline ::testing::AssertionResult isRefusal(const Outcome& o, int exit_code,
                                            const std::string& words) {
    auto failure = [&](const std::string& what) {
        return ::testing::AssertionFailure() << what << "; the output:\n" << o.out;
    };
    if (o.exit_code != exit_code)
        return failure("exit " + std::to_string(o.exit_code) + ", not " +
                       std::to_string(exit_code));
    if (lineCount(o.out) != 1) return failure(std::to_string(lineCount(o.out)) + " lines, not 1");
    if (o.out.find(words) == std::string::npos) return failure("no \"" + words + "\"");
    return ::testing::AssertionSuccess();
}

} // namespace jamsweep::test
