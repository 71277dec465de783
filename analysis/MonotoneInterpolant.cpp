#include "analysis/MonotoneInterpolant.hpp"

#include <algorithm>
#include <cmath>

#include "engine/Error.hpp"

namespace jamsweep::analysis {

namespace {

// The slope at an end node from its interval (width h0, secant d0) and the next one in (h1, d1):
// exact for a quadratic; set to 0 where it has the wrong sign, and to 3 d0 where the data turn
// and it is steeper than that, the bounds within which the cubic stays monotone.
double endSlope(double h0, double h1, double d0, double d1) {
    const double d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (d * d0 <= 0.0) return 0.0;
    if (d0 * d1 < 0.0 && std::abs(d) > 3.0 * std::abs(d0)) return 3.0 * d0;
    return d;
}

} // namespace

MonotoneInterpolant::MonotoneInterpolant(std::vector<double> x, std::vector<double> y)
    : m_x(std::move(x)), m_y(std::move(y)) {
    const std::size_t n = m_x.size();
    if (n < 2 || m_y.size() != n)
        throw Error(ErrorCode::InvalidInput, "interpolation needs two or more points");
    for (std::size_t i = 0; i + 1 < n; ++i)
        if (!(m_x[i + 1] > m_x[i]))
            throw Error(ErrorCode::InvalidInput, "interpolation abscissae must increase");
    std::vector<double> delta(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i)
        delta[i] = (m_y[i + 1] - m_y[i]) / (m_x[i + 1] - m_x[i]);
    // End slopes: the three-point one-sided formula, limited to keep the shape (Moler's pchip,
    // Numerical Computing with MATLAB, sec. 3.6). The end secant alone, used before, misses the
    // curvature of a steep convex ln Pi(nu) on its last interval: on ln Pi = -3 ln(0.645 - nu)
    // with nodes 0.005 apart it put nu* up to 2.9e-4 off there, this 1.46e-4
    // (bench/inversion_leave_one_out.py).
    m_d.assign(n, 0.0);
    if (n == 2) {
        m_d[0] = m_d[1] = delta[0];
    } else {
        m_d[0] = endSlope(m_x[1] - m_x[0], m_x[2] - m_x[1], delta[0], delta[1]);
        m_d[n - 1] =
            endSlope(m_x[n - 1] - m_x[n - 2], m_x[n - 2] - m_x[n - 3], delta[n - 2], delta[n - 3]);
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
        if (delta[i - 1] * delta[i] <= 0.0) continue; // a local extremum: flat there
        // Weighted harmonic mean of the neighbouring secants (Fritsch & Butland), which keeps
        // the cubic monotone on each interval.
        const double h0 = m_x[i] - m_x[i - 1], h1 = m_x[i + 1] - m_x[i];
        const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
        m_d[i] = (w0 + w1) / (w0 / delta[i - 1] + w1 / delta[i]);
    }
}

std::size_t MonotoneInterpolant::interval(double x) const {
    const auto it = std::upper_bound(m_x.begin(), m_x.end(), x);
    const std::size_t j = it == m_x.begin() ? 0 : static_cast<std::size_t>(it - m_x.begin()) - 1;
    return std::min(j, m_x.size() - 2);
}

double MonotoneInterpolant::operator()(double x) const {
    const std::size_t j = interval(x);
    const double h = m_x[j + 1] - m_x[j], t = (x - m_x[j]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * m_y[j] + (t3 - 2 * t2 + t) * h * m_d[j] +
           (-2 * t3 + 3 * t2) * m_y[j + 1] + (t3 - t2) * h * m_d[j + 1];
}

double MonotoneInterpolant::derivative(double x) const {
    const std::size_t j = interval(x);
    const double h = m_x[j + 1] - m_x[j], t = (x - m_x[j]) / h;
    const double t2 = t * t;
    return ((6 * t2 - 6 * t) * m_y[j] + (-6 * t2 + 6 * t) * m_y[j + 1]) / h +
           (3 * t2 - 4 * t + 1) * m_d[j] + (3 * t2 - 2 * t) * m_d[j + 1];
}

double MonotoneInterpolant::linear(double x) const {
    const std::size_t j = interval(x);
    const double t = (x - m_x[j]) / (m_x[j + 1] - m_x[j]);
    return (1 - t) * m_y[j] + t * m_y[j + 1];
}

double MonotoneInterpolant::inverse(double y) const {
    // Bisection on the bracketing interval: the cubic there is monotone.
    std::size_t j = 0;
    while (j + 2 < m_x.size() && y > m_y[j + 1])
        ++j;
    double lo = m_x[j], hi = m_x[j + 1];
    for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        ((*this)(mid) < y ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

} // namespace jamsweep::analysis
