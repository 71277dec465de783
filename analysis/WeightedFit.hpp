#pragma once
// Weighted least-squares polynomial fits y = sum_k c_k (x - x0)^k with standard errors (Eigen).
// When the fit is worse than the error bars allow (chi2 above its 95% quantile for the degrees of
// freedom), the covariance is scaled by chi2/dof (the Birge ratio), so a poor model widens the
// error bars instead of hiding behind them. Below that, chi2 is what noise gives, and scaling would
// inflate honest errors (by about 25% on nu_c and the exponents, tests/analysis).
#include <Eigen/Dense>
#include <vector>

namespace jamsweep::analysis {

struct PolynomialFit {
    double x0 = 0.0;      // the expansion point (the weighted mean of x)
    Eigen::VectorXd coef; // c_0 .. c_degree about x0
    Eigen::MatrixXd cov;  // their covariance, Birge-scaled when chi2 > chiSquare95(dof)
    double chi2 = 0.0;
    int dof = 0;
    bool scaled = false; // the covariance was scaled by chi2/dof (chi2 > chiSquare95(dof))

    double value(double x) const;
    double slopeAt(double x) const;
    // Standard error of value(x), from the covariance.
    double valueError(double x) const;
};

// Needs more points than coefficients; sy > 0 for every point. Throws Error(InvalidInput).
PolynomialFit fitPolynomial(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& sy, int degree);

// A straight line y = a + b x, reported about x = 0.
struct LineFit {
    double intercept = 0.0, slope = 0.0;
    double intercept_err = 0.0, slope_err = 0.0, covariance = 0.0;
    double chi2 = 0.0;
    int dof = 0;
    int points = 0;
    bool scaled = false; // the errors were Birge-scaled (PolynomialFit::scaled)
};

// The 95% quantile of the chi-square distribution with dof degrees of freedom (Wilson-Hilferty,
// within 1% for dof >= 1 of the exact value).
double chiSquare95(int dof);

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sy);

} // namespace jamsweep::analysis
