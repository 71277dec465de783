#pragma once
// The ends of a window of Gamma or I hold within a relative tolerance, so that a value printed to
// 6 digits (as fit prints its window: 10^-4.5 is 3.16228e-05 there) selects the value measured,
// and an I computed as Gamma / sqrt(Pi) (0.1 at Gamma = 10^-2.5 and Pi = 10^-3, up to 5e-14) is
// not cut by the rounding of its last digit.
namespace jamsweep::analysis {

inline constexpr double kWindowTolerance = 1e-5;

// lo <= v <= hi within kWindowTolerance (for positive lo and hi).
inline bool inWindow(double v, double lo, double hi) {
    return v >= lo * (1 - kWindowTolerance) && v <= hi * (1 + kWindowTolerance);
}

} // namespace jamsweep::analysis
