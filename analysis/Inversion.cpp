#include "analysis/Inversion.hpp"
#include "analysis/ErrorFromVariance.hpp"
#include "analysis/NumberText.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/MonotoneInterpolant.hpp"
#include "analysis/WeightedFit.hpp"
#include "analysis/WindowTolerance.hpp"

namespace jamsweep::analysis {

namespace {

std::string fmt(double v) {
    return numberText(v, "%.6g");
}

// The index j of the grid interval [nu_j, nu_j+1] that holds x (the first or last for x outside).
std::size_t bracket(const std::vector<double>& nu, double x) {
    std::size_t j = 0;
    while (j + 2 < nu.size() && x > nu[j + 1])
        ++j;
    return j;
}

// A relative error (or the correlation of two) interpolated linearly in nu between the bracketing
// grid points.
double relativeErrorAt(const std::vector<double>& nu, const std::vector<double>& rel, double x) {
    const std::size_t j = bracket(nu, x);
    const double t = std::clamp((x - nu[j]) / (nu[j + 1] - nu[j]), 0.0, 1.0);
    return (1 - t) * rel[j] + t * rel[j + 1];
}

} // namespace

std::string_view statusName(InversionStatus s) {
    switch (s) {
    case InversionStatus::Ok:
        return "ok";
    case InversionStatus::BelowRange:
        return "below_range";
    case InversionStatus::AboveRange:
        return "above_range";
    case InversionStatus::NotMonotone:
        return "not_monotone";
    case InversionStatus::TooFewPoints:
        return "too_few_points";
    }
    return "?";
}

std::vector<InversionPoint> invertAtPressure(const ModelTable& table, double pi_target) {
    std::vector<InversionPoint> out;
    for (double gamma : table.gammas()) {
        InversionPoint r;
        r.pi_target = pi_target;
        r.gamma = gamma;
        r.inertial = gamma / std::sqrt(pi_target);
        // rho: the correlation of the errors of Sigma and Pi (0 where it is unknown)
        std::vector<double> nu, log_pi, rel_pi, log_sigma, rel_sigma, rho, has_rho;
        for (const StatePoint& p : table.atGamma(gamma)) {
            auto usable = [](const ValueError& v) {
                return v.value > 0.0 && std::isfinite(v.value) && std::isfinite(v.error) &&
                       v.error > 0.0;
            };
            if (!usable(p.pi) || !usable(p.sigma)) continue;
            nu.push_back(p.nu);
            log_pi.push_back(std::log(p.pi.value));
            rel_pi.push_back(p.pi.error / p.pi.value);
            log_sigma.push_back(std::log(p.sigma.value));
            rel_sigma.push_back(p.sigma.error / p.sigma.value);
            const bool known = std::isfinite(p.sigma_pi_corr);
            rho.push_back(known ? std::clamp(p.sigma_pi_corr, -1.0, 1.0) : 0.0);
            has_rho.push_back(known ? 1.0 : 0.0);
        }
        const double y = std::log(pi_target);
        if (nu.size() < 2) {
            r.status = InversionStatus::TooFewPoints;
            r.note = std::to_string(nu.size()) + " volume fraction(s) measured at this Gamma";
            out.push_back(r);
            continue;
        }
        const auto [lo_it, hi_it] = std::minmax_element(log_pi.begin(), log_pi.end());
        if (y < *lo_it || y > *hi_it) {
            r.status = y < *lo_it ? InversionStatus::BelowRange : InversionStatus::AboveRange;
            r.note = "measured Pi " + fmt(std::exp(*lo_it)) + " .. " + fmt(std::exp(*hi_it)) +
                     " over nu " + fmt(nu.front()) + " .. " + fmt(nu.back());
            out.push_back(r);
            continue;
        }
        // Where Pi crosses the target. Pi must rise through it once; a fall elsewhere on the grid
        // (noise far from the target) does not matter, since the interpolation then uses only the
        // rising run of points around the crossing.
        std::vector<std::size_t> crossings;
        bool falls_through = false;
        for (std::size_t i = 0; i + 1 < nu.size(); ++i) {
            const double a = log_pi[i], b = log_pi[i + 1];
            const bool last = i + 2 == nu.size();
            if (b > a && a <= y && (y < b || (last && y == b))) crossings.push_back(i);
            if (b <= a && b <= y && y <= a)
                falls_through = true,
                r.note = "Pi falls from nu = " + fmt(nu[i]) + " to " + fmt(nu[i + 1]);
        }
        if (falls_through || crossings.size() != 1) {
            r.status = InversionStatus::NotMonotone;
            if (r.note.empty()) r.note = "Pi crosses the target more than once";
            out.push_back(r);
            continue;
        }
        std::size_t first = crossings[0], last = crossings[0] + 1;
        while (first > 0 && log_pi[first - 1] < log_pi[first])
            --first;
        while (last + 1 < nu.size() && log_pi[last + 1] > log_pi[last])
            ++last;
        auto slice = [&](const std::vector<double>& v) {
            return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first),
                                       v.begin() + static_cast<std::ptrdiff_t>(last) + 1);
        };
        nu = slice(nu), log_pi = slice(log_pi), rel_pi = slice(rel_pi);
        log_sigma = slice(log_sigma), rel_sigma = slice(rel_sigma);
        rho = slice(rho), has_rho = slice(has_rho);
        const MonotoneInterpolant pi_of_nu(nu, log_pi);
        const MonotoneInterpolant linear_nu_of_pi(log_pi, nu); // only its linear() is used
        r.nu = pi_of_nu.inverse(y);
        // Error of nu: the interpolated relative error of Pi over d ln Pi / d nu, and half the
        // difference from straight-line interpolation as the interpolation's own uncertainty.
        const double slope = pi_of_nu.derivative(r.nu);
        const double e_pi = relativeErrorAt(nu, rel_pi, r.nu);
        const double stat = e_pi / slope;
        const double interp = 0.5 * std::abs(r.nu - linear_nu_of_pi.linear(y));
        r.nu_err = std::hypot(stat, interp);
        // sigma/p at Pi* from the ratio: ln mu = ln(Sigma/Pi) of the grid points, interpolated in
        // nu at nu*. Near jamming Sigma and Pi both diverge while their ratio varies slowly, so
        // the ratio's cubic is well conditioned where ln Sigma's is not, and nu*'s interpolation
        // error reaches it only through the ratio's slope M, not through d ln Sigma/d nu. (Where
        // ln Sigma is affine in ln Pi, both the ratio's cubic and ln Sigma's at the cubic's nu* are
        // exact, since the cubic commutes with affine maps; what differs is the error term.)
        std::vector<double> log_mu(nu.size());
        for (std::size_t i = 0; i < nu.size(); ++i)
            log_mu[i] = log_sigma[i] - log_pi[i];
        const MonotoneInterpolant mu_of_nu(nu, log_mu);
        const double log_m = mu_of_nu(r.nu);
        const double m_slope = mu_of_nu.derivative(r.nu);
        // The interpolation's own uncertainty: half the ratio's cubic's difference from its
        // straight line at nu*, and nu*'s interpolation term carried along the ratio's slope M,
        // added in quadrature. Where ln mu is affine in ln Pi the two cancel exactly and this
        // overstates the error; on a ratio bent in ln Pi at the steep end it understates it up to
        // 2.1 times (tests/analysis/InversionTest.cpp). It replaces nu*'s term carried along
        // S = d ln Sigma/d nu = P + M, which is |S/M| times larger (about 9 near jamming, where
        // sigma/p ~ I^(1/5) makes M = -P/10) and counted the one bend of the grid's ln Pi(nu) once
        // in nu* and again in ln Sigma.
        const double m_interp =
            std::hypot(0.5 * std::abs(log_m - mu_of_nu.linear(r.nu)), m_slope * interp);
        // d ln mu* = d ln Sigma(nu*) - d ln Pi(nu*) + M d nu*, d nu* = -d ln Pi(nu*) / P, so with
        // S = P + M (d ln Sigma / d nu along the grid) the errors of Sigma and Pi enter as
        //   e_s^2 + (S/P)^2 e_p^2 - 2 (S/P) cov,  cov = rho e_s e_p,
        // which the correlation of the runs' Sigma and Pi (rho > 0) makes much smaller than the
        // independent sum. The errors and rho are each interpolated linearly, so rho at nu* lies
        // between its values at the bracketing points. (Until 2026-12-16 the covariance was
        // interpolated and capped at e_s e_p; where the errors change fast between the points it
        // exceeded that, and the cap set rho to 1.)
        const double e_sigma = relativeErrorAt(nu, rel_sigma, r.nu);
        const double s_slope = slope + m_slope;
        const double rho_at = relativeErrorAt(nu, rho, r.nu);
        const double c = rho_at * e_sigma * e_pi;
        const std::size_t j = bracket(nu, r.nu);
        if (has_rho[j] > 0.0 && has_rho[j + 1] > 0.0) r.sigma_pi_corr = rho_at;
        const double rel_s = errorFromVariance(e_sigma * e_sigma + std::pow(s_slope * stat, 2) +
                                               m_interp * m_interp - 2.0 * (s_slope / slope) * c);
        r.friction = std::exp(log_m);
        r.sigma = r.friction * pi_target;
        r.sigma_err = r.sigma * rel_s;
        r.friction_err = r.friction * rel_s;
        r.status = InversionStatus::Ok;
        out.push_back(r);
    }
    return out;
}

FrictionFit fitFriction(const std::vector<InversionPoint>& points, double pi_target, double i_min,
                        double i_max) {
    FrictionFit f;
    f.pi_target = pi_target;
    f.i_min = i_min;
    f.i_max = i_max;
    std::vector<double> x, y, sy;
    for (const InversionPoint& p : points) {
        if (p.status != InversionStatus::Ok || p.pi_target != pi_target) continue;
        if (!inWindow(p.inertial, i_min, i_max)) continue;
        x.push_back(std::log(p.inertial));
        y.push_back(std::log(p.friction));
        sy.push_back(p.friction_err / p.friction);
    }
    f.points = static_cast<int>(x.size());
    if (x.size() < 3) {
        f.problem = "only " + std::to_string(x.size()) + " inverted point(s) with " + fmt(i_min) +
                    " <= I <= " + fmt(i_max) + " (a fit needs 3)";
        return f;
    }
    const LineFit l = fitLine(x, y, sy);
    f.found = true;
    f.phi = l.slope;
    f.phi_err = l.slope_err;
    f.prefactor = std::exp(l.intercept);
    f.chi2 = l.chi2;
    f.dof = l.dof;
    f.error_scaled = l.scaled;
    return f;
}

} // namespace jamsweep::analysis
