#pragma once
// The critical volume fraction nu_c and the exponents alpha, beta of Sigma ~ Gamma^alpha and
// Pi ~ Gamma^beta there (docs/analysis.md gives the method and its error budget).
//
// At each nu, ln Sigma and ln Pi are fitted with a parabola in ln Gamma over the low-Gamma window;
// its curvature is negative below nu_c (the flow curve bends towards Bagnold's Gamma^2) and
// positive above (it flattens towards a yield stress), so nu_c is the zero of the curvature,
// found by a weighted straight line through the curvatures of the volume fractions around the
// sign change. alpha and beta are the slopes of straight-line fits over the same window,
// interpolated to nu_c the same way.
#include <optional>
#include <string>
#include <vector>

#include "analysis/StatePoint.hpp"
#include "analysis/WindowTolerance.hpp"

namespace jamsweep::analysis {

struct CriticalPointOptions {
    // Lower end of the low-Gamma window; empty means the smallest Gamma measured. A larger one
    // lets the fits run on the fast end while the slowest rates are still being measured, and
    // shows how the exponents depend on the window.
    std::optional<double> gamma_min;
    // Upper end of the window; empty means 100 x its lower end (two decades).
    std::optional<double> gamma_max;
    // Volume fractions around the sign change used for the interpolation (at least 2).
    int neighbourhood = 4;
};

// The fits at one nu, for ln Sigma and ln Pi against ln Gamma.
struct FlowCurveShape {
    double nu = 0.0;
    int points = 0;
    double curvature = 0.0, curvature_err = 0.0; // d^2 ln y / d (ln Gamma)^2
    double slope = 0.0, slope_err = 0.0;         // straight-line exponent over the window
};

// The volume fractions a window leaves out because they lack a usable point at one of its
// Gammas; missing[i]: the Gammas that nus[i] lacks, ascending.
struct WindowGaps {
    std::vector<double> nus;
    std::vector<std::vector<double>> missing;
};

struct Crossing {
    bool found = false;
    std::string problem; // why not found
    double nu = 0.0, nu_err = 0.0;
};

struct Exponent {
    bool found = false;
    std::string problem;
    double value = 0.0, error = 0.0;
    double dvalue_dnu = 0.0; // how the window exponent changes with nu near nu_c
};

struct CriticalPoint {
    bool found = false;
    std::string problem;
    double gamma_lo = 0.0, gamma_hi = 0.0; // the window
    std::vector<FlowCurveShape> sigma_shapes, pi_shapes;
    WindowGaps sigma_gaps, pi_gaps; // left out of sigma_shapes, pi_shapes
    Crossing from_sigma, from_pi;
    double nu_c = 0.0, nu_c_err = 0.0;
    Exponent alpha, beta;
    double alpha_beta_cov = 0.0;
    double phi = 0.0, phi_err = 0.0; // 2 (alpha - beta) / (2 - beta)
};

CriticalPoint findCriticalPoint(const ModelTable& table, const CriticalPointOptions& options = {});

// phi = 2 (alpha - beta) / (2 - beta) with first-order error propagation.
struct PhiRelation {
    double phi = 0.0, error = 0.0;
};
PhiRelation phiFromExponents(double alpha, double alpha_err, double beta, double beta_err,
                             double covariance);

} // namespace jamsweep::analysis
