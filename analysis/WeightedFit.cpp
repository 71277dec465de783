#include "analysis/WeightedFit.hpp"
#include "analysis/ErrorFromVariance.hpp"

#include <cmath>
#include <string>

#include "engine/Error.hpp"

namespace jamsweep::analysis {

double PolynomialFit::value(double x) const {
    double v = 0.0, p = 1.0;
    for (Eigen::Index k = 0; k < coef.size(); ++k, p *= x - x0)
        v += coef[k] * p;
    return v;
}

double PolynomialFit::slopeAt(double x) const {
    double v = 0.0, p = 1.0;
    for (Eigen::Index k = 1; k < coef.size(); ++k, p *= x - x0)
        v += static_cast<double>(k) * coef[k] * p;
    return v;
}

double PolynomialFit::valueError(double x) const {
    Eigen::VectorXd g(coef.size());
    double p = 1.0;
    for (Eigen::Index k = 0; k < coef.size(); ++k, p *= x - x0)
        g[k] = p;
    return errorFromVariance(g.dot(cov * g));
}

PolynomialFit fitPolynomial(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& sy, int degree) {
    const std::size_t n = x.size();
    if (degree < 0 || y.size() != n || sy.size() != n)
        throw Error(ErrorCode::Internal, "fitPolynomial: inconsistent input");
    if (n < static_cast<std::size_t>(degree) + 1)
        throw Error(ErrorCode::InvalidInput, "a degree-" + std::to_string(degree) + " fit needs " +
                                                 std::to_string(degree + 1) + " points, got " +
                                                 std::to_string(n));
    double sw = 0.0, swx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(sy[i] > 0.0) || !std::isfinite(sy[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
            throw Error(ErrorCode::InvalidInput,
                        "a fit point has no finite positive error bar or no finite value");
        const double w = 1.0 / (sy[i] * sy[i]);
        sw += w, swx += w * x[i];
    }
    PolynomialFit f;
    f.x0 = swx / sw;
    const int m = degree + 1;
    Eigen::MatrixXd a(n, m);
    Eigen::VectorXd b(n);
    for (std::size_t i = 0; i < n; ++i) {
        double p = 1.0;
        for (int k = 0; k < m; ++k, p *= x[i] - f.x0)
            a(static_cast<Eigen::Index>(i), k) = p / sy[i];
        b[static_cast<Eigen::Index>(i)] = y[i] / sy[i];
    }
    // Normal equations through a QR of the weighted design: stable for the small degrees here.
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    if (qr.rank() < m)
        throw Error(ErrorCode::InvalidInput,
                    "a fit needs " + std::to_string(m) + " distinct abscissae");
    f.coef = qr.solve(b);
    f.cov = (a.transpose() * a).inverse();
    f.chi2 = (a * f.coef - b).squaredNorm();
    f.dof = static_cast<int>(n) - m;
    if (f.dof > 0 && f.chi2 > chiSquare95(f.dof)) {
        f.cov *= f.chi2 / f.dof;
        f.scaled = true;
    }
    return f;
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sy) {
    const PolynomialFit p = fitPolynomial(x, y, sy, 1);
    LineFit l;
    l.slope = p.coef[1];
    l.intercept = p.coef[0] - p.coef[1] * p.x0;
    l.slope_err = std::sqrt(p.cov(1, 1));
    // a = c0 - c1 x0: var(a) = var(c0) + x0^2 var(c1) - 2 x0 cov(c0, c1)
    l.intercept_err =
        errorFromVariance(p.cov(0, 0) + p.x0 * p.x0 * p.cov(1, 1) - 2 * p.x0 * p.cov(0, 1));
    l.covariance = p.cov(0, 1) - p.x0 * p.cov(1, 1);
    l.chi2 = p.chi2;
    l.dof = p.dof;
    l.scaled = p.scaled;
    l.points = static_cast<int>(x.size());
    return l;
}

double chiSquare95(int dof) {
    // Exact for one and two degrees of freedom; beyond, Wilson & Hilferty (1931): (chi2_k /
    // k)^(1/3) is close to normal; z_0.95 = 1.6449.
    if (dof == 1) return 3.8414588206941236;
    if (dof == 2) return 5.9914645471079799; // -2 ln 0.05
    const double k = dof, a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + 1.6448536269514722 * std::sqrt(a), 3);
}

} // namespace jamsweep::analysis
