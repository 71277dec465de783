#pragma once
// An error bar from a variance: the root of a variance that rounding left slightly negative is 0,
// but an unknown variance (NaN) stays unknown. std::max(0.0, NaN) is 0.0, which would print an
// unknown error as a perfect one.
#include <algorithm>
#include <cmath>

namespace jamsweep::analysis {

inline double errorFromVariance(double variance) {
    return std::isnan(variance) ? variance : std::sqrt(std::max(0.0, variance));
}

} // namespace jamsweep::analysis
