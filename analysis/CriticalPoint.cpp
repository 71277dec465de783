#include "analysis/CriticalPoint.hpp"
#include "analysis/ErrorFromVariance.hpp"
#include "analysis/NumberText.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/WeightedFit.hpp"

namespace jamsweep::analysis {

namespace {

std::string fmt(double v) {
    return numberText(v, "%g");
}

std::string commaList(const std::vector<double>& values) {
    std::string s;
    for (double v : values)
        s += (s.empty() ? "" : ", ") + fmt(v);
    return s;
}

// Only volume fractions with a usable point at every Gamma of the window take part, so that every
// curvature and slope is measured over the same range (an unfinished campaign has gaps).
// The volume fractions left out for a gap, with the Gammas they lack, go to `gaps`.
std::vector<FlowCurveShape> shapes(const ModelTable& t, double lo, double hi,
                                   ValueError StatePoint::*field, WindowGaps& gaps) {
    std::vector<double> window;
    for (double g : t.gammas())
        if (inWindow(g, lo, hi)) window.push_back(g);
    std::vector<FlowCurveShape> out;
    for (double nu : t.nus()) {
        std::vector<double> x, y, sy, have;
        for (const StatePoint& p : t.atNu(nu)) {
            const ValueError v = p.*field;
            if (!inWindow(p.gamma, lo, hi)) continue;
            if (!(v.value > 0.0) || !(std::isfinite(v.error) && v.error > 0.0))
                continue; // no log, or no usable error bar
            x.push_back(std::log(p.gamma));
            y.push_back(std::log(v.value));
            sy.push_back(v.error / v.value);
            have.push_back(p.gamma);
        }
        if (x.size() < window.size()) {
            gaps.nus.push_back(nu);
            gaps.missing.emplace_back();
            for (double g : window) // ascending, as t.gammas()
                if (std::none_of(have.begin(), have.end(),
                                 [&](double h) { return sameGridValue(g, h); }))
                    gaps.missing.back().push_back(g);
            continue;
        }
        if (x.size() < 3) continue;
        FlowCurveShape s;
        s.nu = nu;
        s.points = static_cast<int>(x.size());
        const PolynomialFit q = fitPolynomial(x, y, sy, 2);
        s.curvature = 2.0 * q.coef[2];
        s.curvature_err = 2.0 * std::sqrt(q.cov(2, 2));
        const LineFit l = fitLine(x, y, sy);
        s.slope = l.slope;
        s.slope_err = l.slope_err;
        out.push_back(s);
    }
    return out;
}

// The neighbourhood (first, last) of the most significant sign change of the curvature from
// negative to positive, or nothing.
std::optional<std::pair<std::size_t, std::size_t>> signChange(const std::vector<FlowCurveShape>& s,
                                                              int neighbourhood) {
    std::optional<std::size_t> best;
    double best_score = -1.0;
    for (std::size_t j = 0; j + 1 < s.size(); ++j) {
        if (!(s[j].curvature < 0.0 && s[j + 1].curvature >= 0.0)) continue;
        const double score = (s[j + 1].curvature - s[j].curvature) /
                             std::hypot(s[j].curvature_err, s[j + 1].curvature_err);
        if (score > best_score) best_score = score, best = j;
    }
    if (!best) return std::nullopt;
    const std::size_t k = static_cast<std::size_t>(std::max(2, neighbourhood));
    const std::size_t below = (k - 1) / 2; // points at or below j besides j itself
    std::size_t first = *best >= below ? *best - below : 0;
    std::size_t last = std::min(s.size() - 1, first + k - 1);
    first = last + 1 >= k ? last + 1 - k : 0;
    return std::make_pair(first, last);
}

Crossing crossingOnShapes(const std::vector<FlowCurveShape>& s, int neighbourhood,
                          const char* what) {
    Crossing c;
    if (s.size() < 2) {
        c.problem = std::string("fewer than two volume fractions have three or more ") + what +
                    " points in the window";
        return c;
    }
    const auto range = signChange(s, neighbourhood);
    if (!range) {
        const auto sign = [](const FlowCurveShape& f) { return f.curvature < 0.0; };
        const bool all_negative = std::all_of(s.begin(), s.end(), sign);
        const bool all_positive = std::none_of(s.begin(), s.end(), sign);
        const std::string over = " over nu = " + fmt(s.front().nu) + " .. " + fmt(s.back().nu);
        if (all_negative || all_positive)
            c.problem = std::string("the curvature of ln ") + what +
                        " against ln Gamma does not change sign" + over + ": nu_c lies " +
                        (all_negative ? "above" : "below") + " the grid";
        else
            c.problem = std::string("the curvature of ln ") + what +
                        " changes sign only from + to -" + over +
                        " (the wrong way for jamming: noise, or a window too wide)";
        return c;
    }
    std::vector<double> x, y, sy;
    for (std::size_t i = range->first; i <= range->second; ++i) {
        x.push_back(s[i].nu);
        y.push_back(s[i].curvature);
        sy.push_back(s[i].curvature_err);
    }
    const PolynomialFit f = fitPolynomial(x, y, sy, 1);
    const double b = f.coef[1];
    if (!(b > 0.0)) {
        c.problem = std::string("the curvature of ln ") + what +
                    " does not rise with nu around its sign change";
        return c;
    }
    // Root of c0 + b (nu - x0): nu = x0 - c0 / b, by the delta method.
    const double d = -f.coef[0] / b;
    if (f.x0 + d < x.front() || f.x0 + d > x.back()) {
        c.problem = std::string("the line through the curvatures of ln ") + what +
                    " puts its root at nu = " + fmt(f.x0 + d) + ", outside the volume fractions " +
                    fmt(x.front()) + " .. " + fmt(x.back()) + " it was fitted on";
        return c;
    }
    c.found = true;
    c.nu = f.x0 + d;
    const double var = (f.cov(0, 0) + d * d * f.cov(1, 1) + 2.0 * d * f.cov(0, 1)) / (b * b);
    c.nu_err = errorFromVariance(var);
    return c;
}

// What a "not found" leaves unsaid when the window has gaps: which volume fractions sat out,
// each run of them that lacks the same Gammas together.
std::string gapsNote(const WindowGaps& gaps) {
    if (gaps.nus.empty()) return "";
    std::string note = "; left out, lacking a usable point in the window:";
    for (std::size_t i = 0; i < gaps.nus.size();) {
        std::size_t j = i + 1;
        while (j < gaps.nus.size() && gaps.missing[j] == gaps.missing[i])
            ++j;
        const std::vector<double> nus(gaps.nus.begin() + static_cast<std::ptrdiff_t>(i),
                                      gaps.nus.begin() + static_cast<std::ptrdiff_t>(j));
        note += (i == 0 ? " nu = " : "; nu = ") + commaList(nus) +
                " (Gamma = " + commaList(gaps.missing[i]) + ")";
        i = j;
    }
    return note;
}

Crossing crossing(const std::vector<FlowCurveShape>& s, int neighbourhood, const char* what,
                  const WindowGaps& gaps) {
    Crossing c = crossingOnShapes(s, neighbourhood, what);
    if (!c.found) c.problem += gapsNote(gaps);
    return c;
}

// The window exponent interpolated to nu_c with a line through the neighbourhood's slopes.
Exponent exponentAt(const std::vector<FlowCurveShape>& s, double nu_c, double nu_c_err,
                    int neighbourhood) {
    std::vector<std::size_t> order(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return std::abs(s[a].nu - nu_c) < std::abs(s[b].nu - nu_c);
    });
    Exponent e;
    if (s.size() < 2) {
        e.problem = "fewer than two volume fractions with a complete window";
        return e;
    }
    const std::size_t k = std::min(s.size(), static_cast<std::size_t>(std::max(2, neighbourhood)));
    std::vector<double> x, y, sy;
    for (std::size_t i = 0; i < k; ++i) {
        x.push_back(s[order[i]].nu);
        y.push_back(s[order[i]].slope);
        sy.push_back(s[order[i]].slope_err);
    }
    const PolynomialFit f = fitPolynomial(x, y, sy, 1);
    e.found = true;
    e.value = f.value(nu_c);
    e.dvalue_dnu = f.coef[1];
    e.error = std::hypot(f.valueError(nu_c), e.dvalue_dnu * nu_c_err);
    return e;
}

} // namespace

PhiRelation phiFromExponents(double alpha, double alpha_err, double beta, double beta_err,
                             double covariance) {
    PhiRelation r;
    const double d = 2.0 - beta;
    r.phi = 2.0 * (alpha - beta) / d;
    const double ga = 2.0 / d;
    const double gb = 2.0 * (alpha - 2.0) / (d * d);
    r.error = errorFromVariance(ga * ga * alpha_err * alpha_err + gb * gb * beta_err * beta_err +
                                2.0 * ga * gb * covariance);
    return r;
}

CriticalPoint findCriticalPoint(const ModelTable& table, const CriticalPointOptions& options) {
    CriticalPoint cp;
    const std::vector<double> gammas = table.gammas();
    if (gammas.empty()) {
        cp.problem = "no constant-volume results";
        return cp;
    }
    // The window starts at the smallest measured Gamma at or above gamma_min.
    cp.gamma_lo = gammas.front();
    if (options.gamma_min) {
        const auto first = std::find_if(gammas.begin(), gammas.end(), [&](double g) {
            return g >= *options.gamma_min * (1 - kWindowTolerance);
        });
        if (first == gammas.end()) {
            cp.problem = "the Gamma window is empty (no Gamma at or above gamma-min " +
                         fmt(*options.gamma_min) + "; the largest is " + fmt(gammas.back()) + ")";
            return cp;
        }
        cp.gamma_lo = *first;
    }
    cp.gamma_hi = options.gamma_max ? *options.gamma_max : 100.0 * cp.gamma_lo;
    if (!(cp.gamma_hi > cp.gamma_lo)) {
        cp.problem = "the Gamma window is empty (gamma-max " + fmt(cp.gamma_hi) +
                     " is not above its lower end " + fmt(cp.gamma_lo) + ")";
        return cp;
    }
    cp.sigma_shapes = shapes(table, cp.gamma_lo, cp.gamma_hi, &StatePoint::sigma, cp.sigma_gaps);
    cp.pi_shapes = shapes(table, cp.gamma_lo, cp.gamma_hi, &StatePoint::pi, cp.pi_gaps);
    cp.from_sigma = crossing(cp.sigma_shapes, options.neighbourhood, "Sigma", cp.sigma_gaps);
    cp.from_pi = crossing(cp.pi_shapes, options.neighbourhood, "Pi", cp.pi_gaps);
    const Crossing& s = cp.from_sigma;
    const Crossing& p = cp.from_pi;
    if (!s.found && !p.found) {
        cp.problem = s.problem;
        return cp;
    }
    if (s.found && p.found) {
        // Weighted mean of the two estimates. When they disagree by more than their errors allow
        // (chi2 > 1 for one degree of freedom), the error is scaled by sqrt(chi2), the Particle
        // Data Group's scale factor: two curves measure one nu_c, and their spread is evidence.
        const double ws = 1.0 / (s.nu_err * s.nu_err), wp = 1.0 / (p.nu_err * p.nu_err);
        cp.nu_c = (ws * s.nu + wp * p.nu) / (ws + wp);
        const double chi2 =
            (s.nu - p.nu) * (s.nu - p.nu) / (s.nu_err * s.nu_err + p.nu_err * p.nu_err);
        cp.nu_c_err = std::max(1.0, std::sqrt(chi2)) / std::sqrt(ws + wp);
    } else {
        const Crossing& one = s.found ? s : p;
        cp.nu_c = one.nu;
        cp.nu_c_err = one.nu_err;
    }
    cp.found = true;
    cp.alpha = exponentAt(cp.sigma_shapes, cp.nu_c, cp.nu_c_err, options.neighbourhood);
    cp.beta = exponentAt(cp.pi_shapes, cp.nu_c, cp.nu_c_err, options.neighbourhood);
    if (!cp.alpha.found || !cp.beta.found) {
        cp.found = false;
        cp.problem = "nu_c = " + fmt(cp.nu_c) + " but no " +
                     (cp.alpha.found ? "beta: " + cp.beta.problem : "alpha: " + cp.alpha.problem);
        return cp;
    }
    // The exponents share nu_c; that is the correlation kept (docs/analysis.md).
    cp.alpha_beta_cov = cp.alpha.dvalue_dnu * cp.beta.dvalue_dnu * cp.nu_c_err * cp.nu_c_err;
    const PhiRelation phi = phiFromExponents(cp.alpha.value, cp.alpha.error, cp.beta.value,
                                             cp.beta.error, cp.alpha_beta_cov);
    cp.phi = phi.phi;
    cp.phi_err = phi.error;
    return cp;
}

} // namespace jamsweep::analysis
