#pragma once
// The constant-pressure friction curve from constant-volume data (the paper's Sec. 4): at each
// Gamma of the grid, the nu* with Pi(Gamma, nu*) = Pi* by monotone interpolation of ln Pi in nu,
// and sigma/p there by the same interpolation of the ratio ln(Sigma/Pi) in nu (Sigma* = (sigma/p)
// Pi*); then I = Gamma / sqrt(Pi*). A target outside the measured Pi range at that Gamma is
// reported as out of range, never extrapolated.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/StatePoint.hpp"

namespace jamsweep::analysis {

enum class InversionStatus {
    Ok,
    BelowRange,  // Pi* below Pi at the smallest nu measured at this Gamma
    AboveRange,  // Pi* above Pi at the largest nu
    NotMonotone, // Pi does not increase with nu at this Gamma
    TooFewPoints // fewer than two volume fractions with a positive Pi and an error bar
};
std::string_view statusName(InversionStatus s); // ok, below_range, above_range, ...

struct InversionPoint {
    double pi_target = 0.0, gamma = 0.0;
    InversionStatus status = InversionStatus::TooFewPoints;
    std::string note; // for a status other than Ok: the measured range, or where it turns
    double nu = 0.0, nu_err = 0.0;
    double sigma = 0.0, sigma_err = 0.0;
    // I = Gamma / sqrt(Pi*) is exact: Gamma is set and Pi* is the target; the uncertainty of the
    // state is carried by nu.
    double inertial = 0.0, inertial_err = 0.0;
    double friction = 0.0, friction_err = 0.0; // Sigma / Pi*
    // The correlation of the errors of Sigma and Pi at nu*, interpolated from the bracketing
    // points; NaN when one of them has none (that point's covariance then counts as 0, which
    // overstates the error of Sigma*).
    double sigma_pi_corr = std::numeric_limits<double>::quiet_NaN();
};

std::vector<InversionPoint> invertAtPressure(const ModelTable& table, double pi_target);

// phi from a weighted fit of ln(sigma/p) against ln I over i_min <= I <= i_max.
struct FrictionFit {
    double pi_target = 0.0, i_min = 0.0, i_max = 0.0;
    bool found = false;
    std::string problem;
    int points = 0;
    double phi = 0.0, phi_err = 0.0;
    double prefactor = 0.0; // sigma/p at I = 1 on the fitted line
    double chi2 = 0.0;
    int dof = 0;
    bool error_scaled = false; // phi_err scaled up by sqrt(chi2 / dof): one power law fits badly
};

FrictionFit fitFriction(const std::vector<InversionPoint>& points, double pi_target, double i_min,
                        double i_max);

} // namespace jamsweep::analysis
