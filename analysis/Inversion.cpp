#include "analysis/Inversion.hpp"
#include "analysis/NumberText.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/MonotoneInterpolant.hpp"
#include "analysis/WeightedFit.hpp"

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

// Relative error (or relative covariance) interpolated linearly in nu between the bracketing grid
// points.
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
        // cov: rho e_sigma e_pi, the relative covariance of Sigma and Pi (0 where rho is unknown)
        std::vector<double> nu, log_pi, rel_pi, log_sigma, rel_sigma, cov, has_rho;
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
            cov.push_back(known ? p.sigma_pi_corr * rel_sigma.back() * rel_pi.back() : 0.0);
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
        cov = slice(cov), has_rho = slice(has_rho);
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
        const MonotoneInterpolant sigma_of_nu(nu, log_sigma);
        const double log_s = sigma_of_nu(r.nu);
        const double s_interp = 0.5 * std::abs(log_s - sigma_of_nu.linear(r.nu));
        // d ln Sigma* = d ln Sigma(nu*) + S d nu*, d nu* = -d ln Pi(nu*) / P (S, P: the slopes of
        // ln Sigma and ln Pi in nu), so the errors of Sigma and Pi enter as
        //   e_s^2 + (S/P)^2 e_p^2 - 2 (S/P) cov,  cov = rho e_s e_p,
        // which the correlation of the runs' Sigma and Pi (rho > 0) makes much smaller than the
        // independent sum. The covariance is interpolated like the errors, and kept within
        // +-e_s e_p (|rho| <= 1 after interpolation).
        const double e_sigma = relativeErrorAt(nu, rel_sigma, r.nu);
        const double s_slope = sigma_of_nu.derivative(r.nu);
        const double c =
            std::clamp(relativeErrorAt(nu, cov, r.nu), -e_sigma * e_pi, e_sigma * e_pi);
        const std::size_t j = bracket(nu, r.nu);
        if (has_rho[j] > 0.0 && has_rho[j + 1] > 0.0 && e_sigma * e_pi > 0.0)
            r.sigma_pi_corr = c / (e_sigma * e_pi);
        const double rel_s =
            std::sqrt(std::max(0.0, e_sigma * e_sigma + std::pow(s_slope * r.nu_err, 2) +
                                        s_interp * s_interp - 2.0 * (s_slope / slope) * c));
        r.sigma = std::exp(log_s);
        r.sigma_err = r.sigma * rel_s;
        r.friction = r.sigma / pi_target;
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
        if (p.inertial < i_min || p.inertial > i_max) continue;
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
    return f;
}

} // namespace jamsweep::analysis
