#pragma once
// Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson, SIAM J. Numer. Anal. 17, 238
// (1980)): through monotone data it never overshoots, so it can be inverted uniquely. Inner slopes
// are the weighted harmonic means of the secants (Fritsch & Butland), end slopes the limited
// three-point formula (Moler's pchip): MATLAB's pchip and SciPy's PchipInterpolator.
#include <vector>

namespace jamsweep::analysis {

class MonotoneInterpolant {
public:
    // x strictly increasing, at least two points. Throws Error(InvalidInput) otherwise.
    MonotoneInterpolant(std::vector<double> x, std::vector<double> y);

    double operator()(double x) const;
    double derivative(double x) const;
    // The straight-line interpolation through the same data (to size the interpolation error).
    double linear(double x) const;
    // The x in [x_front, x_back] with value y, for data increasing in x; requires y within the
    // range of the data.
    double inverse(double y) const;

    const std::vector<double>& xs() const noexcept { return m_x; }
    const std::vector<double>& ys() const noexcept { return m_y; }

private:
    std::size_t interval(double x) const;
    std::vector<double> m_x, m_y, m_d; // knots, values, derivatives
};

} // namespace jamsweep::analysis
