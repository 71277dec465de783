#include "analysis/Report.hpp"
#include "store/UtcTime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "analysis/CsvFile.hpp"
#include "analysis/Gnuplot.hpp"
#include "analysis/NumberText.hpp"

namespace jamsweep::analysis {

namespace {

std::string fmt(const char* f, double v) {
    return numberText(v, f);
}
std::string g(double v) {
    return fmt("%g", v);
}

// "0.6412 ± 0.0021", with the error's two leading digits setting the precision.
std::string pm(double v, double e) {
    if (!std::isfinite(e) || e <= 0.0) return fmt("%.5g", v);
    const int digits = std::max(0, 1 - static_cast<int>(std::floor(std::log10(e))));
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, v, digits, e);
    return buf;
}

std::string sigmas(double ours, double err, double paper) {
    if (!(err > 0.0)) return "";
    return fmt("%+.1fσ", (ours - paper) / err);
}

// gnuplot's enhanced-text power of ten, e.g. 10^{-3}
std::string decade(double v) {
    const double l = std::log10(v);
    if (std::abs(l - std::round(l)) < 1e-9) return "10^{" + fmt("%.0f", std::round(l)) + "}";
    return g(v);
}

// The paper's dimensionless symbols for each law (gnuplot enhanced text).
struct Symbols {
    std::string gamma, sigma, pi;
};
Symbols symbolsFor(const std::string& law) {
    if (law == "hertz")
        return {"Γ' = γ(m/k''a^{1/2})^{1/2}", "Σ' = σa^{1/2}/k''", "Π' = pa^{1/2}/k''"};
    if (law == "hertz-relative") return {"Γ = γ(ma/k')^{1/2}", "Σ = σa^2/k'", "Π = pa^2/k'"};
    return {"Γ = γ(m/k)^{1/2}", "Σ = σa/k", "Π = pa/k"};
}

// Twelve colours that stay apart on white, cycled per series.
const char* colour(std::size_t i) {
    static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                     "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
                                     "#7f7f7f", "#bcbd22", "#000080", "#800000"};
    return kColours[i % 12];
}

std::string preamble(const std::string& png, const std::string& title) {
    // The title is centred on the whole canvas, not on the plot (which the key outside on the
    // right makes narrower than a long title: gnuplot's own title would be cut off at the left).
    return "# Written by jamsweep report; rerun with: gnuplot " + png.substr(0, png.size() - 4) +
           ".gp\nset terminal pngcairo size 960,700 enhanced font 'DejaVu Sans,12'\n"
           "set encoding utf8\nset output '" +
           png + "'\nset datafile separator ','\nset tmargin 3\nset label 100 \"" + title +
           "\" at screen 0.5, screen 0.97 center noenhanced\nset grid lc rgb '#dddddd'\n"
           "set key outside right top spacing 1.1\n";
}

// Labelled tics for a log axis that spans less than about a decade and a half, where gnuplot
// would label only the powers of ten (one or none): 1, 2, 3, 5 times each power inside it.
std::string narrowLogTics(const char* axis, double lo, double hi) {
    if (!(lo > 0.0) || !(hi > lo) || hi / lo > 30.0) return "";
    std::string list;
    for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= std::ceil(std::log10(hi)); ++e)
        for (double m : {1.0, 2.0, 3.0, 5.0}) {
            const double v = m * std::pow(10.0, e);
            if (v < lo || v > hi) continue;
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.6g", v);
            list += (list.empty() ? "" : ", ") + std::string(buf);
        }
    if (list.empty()) return "";
    return std::string("set format ") + axis + " '%g'\nset " + axis + "tics (" + list + ")\n";
}

struct Range {
    double lo = INFINITY, hi = -INFINITY;
    void add(double v) {
        if (v > 0.0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    bool valid() const { return lo <= hi; }
    std::string logRange(double pad = 2.0) const {
        if (!valid()) return "[*:*]";
        char buf[64];
        std::snprintf(buf, sizeof buf, "[%.6g:%.6g]", lo / pad, hi * pad);
        return buf;
    }
};

// Space-separated words for a gnuplot word list.
std::string words(const std::vector<std::string>& items) {
    std::string s;
    for (const std::string& w : items) {
        if (!s.empty()) s += ' ';
        s += w;
    }
    return s;
}

std::string numberWords(const std::vector<double>& values) {
    std::vector<std::string> w;
    for (double v : values)
        w.push_back(fmt("%.12g", v));
    return words(w);
}

std::string colourWords(std::size_t n) {
    std::vector<std::string> w;
    for (std::size_t i = 0; i < n; ++i)
        w.emplace_back(colour(i));
    return words(w);
}

std::string nuList(const ModelTable& t) {
    return numberWords(t.nus());
}

// One row of a comparison with the paper: what, our value, the paper's, and the difference.
struct ComparisonRow {
    std::string quantity, ours, paper, deviation;
};

std::vector<ComparisonRow> comparisonRows(const ModelAnalysis& a) {
    const CriticalPoint& c = a.critical;
    std::vector<ComparisonRow> rows;
    auto row = [&](const std::string& q, double v, double e, std::optional<double> paper,
                   const std::string& paper_text) {
        rows.push_back({q, pm(v, e), paper ? paper_text : std::string("not given"),
                        paper ? sigmas(v, e, *paper) : std::string()});
    };
    if (c.found) {
        rows.push_back(
            {"ν_c",
             pm(c.nu_c, c.nu_c_err) + " (from Σ: " +
                 (c.from_sigma.found ? pm(c.from_sigma.nu, c.from_sigma.nu_err) : "none") +
                 "; from Π: " + (c.from_pi.found ? pm(c.from_pi.nu, c.from_pi.nu_err) : "none") +
                 ")",
             "not given numerically", ""});
        row("α (Σ ∝ Γ^α at ν_c)", c.alpha.value, c.alpha.error, a.paper.alpha, "5/7 = 0.714");
        if (a.paper.later_alpha) {
            // Both errors count here: the later value has one of its own.
            const double e = std::hypot(c.alpha.error, a.paper.later_alpha_err.value_or(0.0));
            rows.push_back({"α, against later work", pm(c.alpha.value, c.alpha.error),
                            pm(*a.paper.later_alpha, a.paper.later_alpha_err.value_or(0.0)) + " (" +
                                std::string(a.paper.later_alpha_source) + ")",
                            sigmas(c.alpha.value, e, *a.paper.later_alpha) + " (combined error)"});
        }
        row("β (Π ∝ Γ^β at ν_c)", c.beta.value, c.beta.error, a.paper.beta, "4/7 = 0.571");
        row("φ = 2(α − β)/(2 − β)", c.phi, c.phi_err, a.paper.phi_relation, "1/5");
    } else {
        rows.push_back({"ν_c", "not found: " + c.problem, "", ""});
    }
    for (const FrictionFit& f : a.friction_fits) {
        const std::string q = "φ fitted on σ/p(I), Π = " + g(f.pi_target) + ", " + g(f.i_min) +
                              " ≤ I ≤ " + g(f.i_max) + " (" + std::to_string(f.points) + " points)";
        if (f.found) {
            row(q, f.phi, f.phi_err, a.paper.phi, "1/5");
            // chi^2 says whether one power law describes the points (the error is Birge-scaled
            // when it does not).
            if (f.dof > 0)
                rows.back().ours +=
                    " (χ² = " + fmt("%.3g", f.chi2) + " for " + std::to_string(f.dof) + ")";
        } else
            rows.push_back({q, "not fitted: " + f.problem, "", ""});
    }
    // The direct runs against the inversion, summed up: chi^2 of the deviations and the largest,
    // and the largest difference of sigma/p in value. Where a run lacks the correlation of its
    // Sigma and Pi (schema 5 and older), sigma/p's error treats them as independent, an upper bound
    // that makes chi^2 small; the row says at how many points, and the value says how close.
    int compared = 0, independent = 0;
    double chi2_nu = 0.0, chi2_f = 0.0, worst_nu = 0.0, worst_f = 0.0, worst_f_rel = 0.0;
    for (const DirectComparison& d : a.direct) {
        if (!d.compared) continue;
        ++compared;
        if (!std::isfinite(d.direct.sigma_pi_corr) || !std::isfinite(d.inverted.sigma_pi_corr))
            ++independent;
        chi2_nu += d.nu_deviation * d.nu_deviation;
        chi2_f += d.friction_deviation * d.friction_deviation;
        worst_nu = std::max(worst_nu, std::abs(d.nu_deviation));
        worst_f = std::max(worst_f, std::abs(d.friction_deviation));
        worst_f_rel = std::max(worst_f_rel, std::abs(d.friction.value / d.inverted.friction - 1.0));
    }
    if (!a.direct.empty()) {
        const std::string q = "direct constant-pressure runs against the inversion (" +
                              std::to_string(compared) + " of " + std::to_string(a.direct.size()) +
                              " comparable)";
        rows.push_back(
            {q,
             compared == 0
                 ? std::string("none inside the inverted range")
                 : "ν: χ² = " + fmt("%.1f", chi2_nu) + " for " + std::to_string(compared) +
                       ", largest " + fmt("%.1fσ", worst_nu) +
                       "; σ/p: χ² = " + fmt("%.1f", chi2_f) + ", largest " + fmt("%.1fσ", worst_f) +
                       ", in value within " + fmt("%.2g%%", 100.0 * worst_f_rel) +
                       (independent == 0 ? std::string()
                                         : " (σ/p errors of " + std::to_string(independent) +
                                               " treat Σ and Π as independent, which overstates "
                                               "them: runs without their correlation)"),
             "agree (the paper's premise)", ""});
    }
    if (a.energy.found) {
        std::string nus;
        for (double nu : a.energy.fit_nus)
            nus += (nus.empty() ? "" : ", ") + g(nu);
        const std::string q = "energy balance: ν T^{3/2} ∝ (ΣΓ)^p, ν = " + nus;
        if (a.energy.near_nu_c || !a.paper.energy_exponent)
            row(q, a.energy.exponent, a.energy.exponent_err, a.paper.energy_exponent, "≈ 0.9");
        else
            rows.push_back({q, pm(a.energy.exponent, a.energy.exponent_err),
                            "≈ 0.9 at two ν near ν_c: not compared (no ν_c in this window, so "
                            "fitted on every ν)",
                            ""});
        rows.push_back({"energy balance: ν T^{3/2} / (ΣΓ) over the same points",
                        fmt("%.3g", a.energy.ratio_min) + " to " + fmt("%.3g", a.energy.ratio_max),
                        "Eq. 7's ≃, a scaling: no constant given", ""});
    }
    rows.push_back({"dissipation / (ΣΓ) − 1, largest over the points",
                    a.energy.points.empty()
                        ? std::string("no constant-volume points")
                        : fmt("%+.2f%%", 100.0 * a.energy.identity_max_deviation) + " (largest " +
                              fmt("%.1f", a.energy.identity_max_pull) + "σ)",
                    "0 (steady-state identity)", ""});
    return rows;
}

// Every model's comparison in one table, at the top of the report.
std::string comparisonSummary(const std::vector<ModelAnalysis>& all) {
    std::ostringstream s;
    s << "## The paper against jamsweep\n\nEach model's fits over its window for ν_c and the "
         "exponents (by default the slowest two decades of Γ measured; the per-model sections "
         "give the window, its dependence and the details):\n\n| model | quantity | jamsweep | "
         "paper | ours − paper |\n"
         "|---|---|---|---|---|\n";
    for (const ModelAnalysis& a : all)
        for (const ComparisonRow& r : comparisonRows(a))
            s << "| " << a.table.model.law << " | " << r.quantity << " | " << r.ours << " | "
              << r.paper << " | " << r.deviation << " |\n";
    s << "\n";
    return s.str();
}

class ModelReport {
public:
    ModelReport(const ModelAnalysis& a, std::string slug, std::filesystem::path dir)
        : m_a(a), m_slug(std::move(slug)), m_dir(std::move(dir)) {}

    std::vector<std::filesystem::path> writeData();
    // (script, png) pairs
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> writeScripts();
    std::string markdown(const std::vector<std::filesystem::path>& figures) const;

private:
    std::filesystem::path file(const std::string& suffix) const {
        return m_dir / (m_slug + "-" + suffix);
    }
    std::filesystem::path writeFlowCurves() const;
    std::filesystem::path writeWindows() const;
    std::filesystem::path writeNuC() const;
    std::filesystem::path writeEnergyBalance() const;
    std::filesystem::path writeInversion() const;
    std::filesystem::path writeFrictionFits() const;
    std::filesystem::path writeDirect() const;
    std::string flowCurveScript(bool pi) const;
    std::string energyScript() const;
    std::string frictionScript() const;
    std::string criticalScript() const;

    const ModelAnalysis& m_a;
    std::string m_slug;
    std::filesystem::path m_dir;
};

// Every state point's means and errors (Figs 1-2's data).
std::filesystem::path ModelReport::writeFlowCurves() const {
    CsvFile f(file("flow-curves.csv"),
              {"nu", "gamma", "sigma", "sigma_err", "pi", "pi_err", "temperature",
               "temperature_err", "coordination", "coordination_err", "dissipation",
               "dissipation_err", "runs", "strain", "sigma_rel_err", "pi_rel_err"});
    for (const StatePoint& p : m_a.table.points) {
        f.add(p.nu).add(p.gamma);
        for (const ValueError* v :
             {&p.sigma, &p.pi, &p.temperature, &p.coordination, &p.dissipation})
            f.add(v->value).add(v->error);
        f.add(static_cast<double>(p.runs)).add(p.strain);
        f.add(p.sigma.error / p.sigma.value).add(p.pi.error / p.pi.value);
        f.endRow();
    }
    return f.commit();
}

// nu_c and the exponents in each Gamma window.
std::filesystem::path ModelReport::writeWindows() const {
    CsvFile f(file("windows.csv"), {"gamma_min", "gamma_max", "nu_c", "nu_c_err", "nu_c_sigma",
                                    "nu_c_sigma_err", "nu_c_pi", "nu_c_pi_err", "alpha",
                                    "alpha_err", "beta", "beta_err", "phi", "phi_err", "problem"});
    for (const CriticalPoint& w : m_a.windows) {
        f.add(w.gamma_lo).add(w.gamma_hi);
        auto maybe = [&](bool found, double v, double e) {
            if (found)
                f.add(v).add(e);
            else
                f.addEmpty().addEmpty();
        };
        maybe(w.found, w.nu_c, w.nu_c_err);
        maybe(w.from_sigma.found, w.from_sigma.nu, w.from_sigma.nu_err);
        maybe(w.from_pi.found, w.from_pi.nu, w.from_pi.nu_err);
        maybe(w.alpha.found, w.alpha.value, w.alpha.error);
        maybe(w.beta.found, w.beta.value, w.beta.error);
        maybe(w.found, w.phi, w.phi_err);
        f.add(w.found ? std::string() : w.problem);
        f.endRow();
    }
    return f.commit();
}

// Each nu's curvature and slope of ln Sigma and ln Pi against ln Gamma in the window (how nu_c is
// found).
std::filesystem::path ModelReport::writeNuC() const {
    CsvFile f(file("nu-c.csv"), {"nu", "sigma_points", "sigma_curvature", "sigma_curvature_err",
                                 "sigma_slope", "sigma_slope_err", "pi_points", "pi_curvature",
                                 "pi_curvature_err", "pi_slope", "pi_slope_err"});
    for (double nu : m_a.table.nus()) {
        f.add(nu);
        for (const auto* shapes : {&m_a.critical.sigma_shapes, &m_a.critical.pi_shapes}) {
            const auto it = std::find_if(shapes->begin(), shapes->end(),
                                         [&](const auto& s) { return sameGridValue(s.nu, nu); });
            if (it == shapes->end()) {
                for (int k = 0; k < 5; ++k)
                    f.addEmpty();
                continue;
            }
            f.add(static_cast<double>(it->points)).add(it->curvature).add(it->curvature_err);
            f.add(it->slope).add(it->slope_err);
        }
        f.endRow();
    }
    return f.commit();
}

// The energy balance's points (Eq. 7).
std::filesystem::path ModelReport::writeEnergyBalance() const {
    CsvFile f(file("energy-balance.csv"),
              {"nu", "gamma", "sigma_gamma", "sigma_gamma_err", "nu_t32", "nu_t32_err",
               "dissipation", "dissipation_err", "in_fit"});
    for (const EnergyBalancePoint& e : m_a.energy.points) {
        const bool in_fit = std::any_of(m_a.energy.fit_nus.begin(), m_a.energy.fit_nus.end(),
                                        [&](double v) { return sameGridValue(v, e.nu); });
        f.add(e.nu).add(e.gamma).add(e.work).add(e.work_err).add(e.haff).add(e.haff_err);
        f.add(e.dissipation).add(e.dissipation_err).add(in_fit ? 1.0 : 0.0);
        f.endRow();
    }
    return f.commit();
}

// The inversion at each target pressure and Gamma.
std::filesystem::path ModelReport::writeInversion() const {
    CsvFile f(file("inversion.csv"),
              {"pi_target", "gamma", "status", "nu", "nu_err", "inertial_number",
               "inertial_number_err", "friction", "friction_err", "sigma", "sigma_err", "note",
               "sigma_pi_corr"});
    for (const InversionPoint& p : m_a.inversion) {
        f.add(p.pi_target).add(p.gamma).add(std::string(statusName(p.status)));
        if (p.status == InversionStatus::Ok) {
            f.add(p.nu).add(p.nu_err).add(p.inertial).add(p.inertial_err);
            f.add(p.friction).add(p.friction_err).add(p.sigma).add(p.sigma_err);
        } else {
            f.addEmpty().addEmpty().add(p.inertial).add(p.inertial_err);
            for (int k = 0; k < 4; ++k)
                f.addEmpty();
        }
        f.add(p.note);
        f.add(p.status == InversionStatus::Ok ? p.sigma_pi_corr : std::nan(""));
        f.endRow();
    }
    return f.commit();
}

// The phi fits on the inverted sigma/p(I).
std::filesystem::path ModelReport::writeFrictionFits() const {
    CsvFile f(file("friction-fits.csv"), {"pi_target", "i_min", "i_max", "points", "phi", "phi_err",
                                          "prefactor", "chi2", "dof", "problem"});
    for (const FrictionFit& ff : m_a.friction_fits) {
        f.add(ff.pi_target).add(ff.i_min).add(ff.i_max).add(static_cast<double>(ff.points));
        if (ff.found)
            f.add(ff.phi)
                .add(ff.phi_err)
                .add(ff.prefactor)
                .add(ff.chi2)
                .add(static_cast<double>(ff.dof));
        else
            for (int k = 0; k < 5; ++k)
                f.addEmpty();
        f.add(ff.problem);
        f.endRow();
    }
    return f.commit();
}

// The direct constant-pressure runs against the inversion.
std::filesystem::path ModelReport::writeDirect() const {
    CsvFile f(file("direct.csv"), {"pi_target",
                                   "gamma",
                                   "nu",
                                   "nu_err",
                                   "sigma",
                                   "sigma_err",
                                   "pi",
                                   "pi_err",
                                   "inertial_number",
                                   "inertial_number_err",
                                   "friction",
                                   "friction_err",
                                   "runs",
                                   "strain",
                                   "compared",
                                   "inverted_nu",
                                   "inverted_nu_err",
                                   "inverted_friction",
                                   "inverted_friction_err",
                                   "nu_deviation",
                                   "friction_deviation",
                                   "note",
                                   "sigma_pi_corr",
                                   "inverted_sigma_pi_corr"});
    for (const DirectComparison& d : m_a.direct) {
        f.add(d.direct.pi_target).add(d.direct.gamma);
        for (const ValueError* v :
             {&d.direct.nu, &d.direct.sigma, &d.direct.pi, &d.inertial, &d.friction})
            f.add(v->value).add(v->error);
        f.add(static_cast<double>(d.direct.runs)).add(d.direct.strain);
        f.add(d.compared ? 1.0 : 0.0);
        if (d.compared)
            f.add(d.inverted.nu)
                .add(d.inverted.nu_err)
                .add(d.inverted.friction)
                .add(d.inverted.friction_err)
                .add(d.nu_deviation)
                .add(d.friction_deviation);
        else
            for (int k = 0; k < 6; ++k)
                f.addEmpty();
        f.add(d.note);
        f.add(d.direct.sigma_pi_corr).add(d.compared ? d.inverted.sigma_pi_corr : std::nan(""));
        f.endRow();
    }
    return f.commit();
}

std::vector<std::filesystem::path> ModelReport::writeData() {
    std::vector<std::filesystem::path> out = {writeFlowCurves(), writeWindows(),
                                              writeNuC(),        writeEnergyBalance(),
                                              writeInversion(),  writeFrictionFits()};
    if (!m_a.direct.empty()) out.push_back(writeDirect());
    return out;
}

std::string ModelReport::flowCurveScript(bool pi) const {
    const ModelTable& t = m_a.table;
    const std::string png = m_slug + (pi ? "-pi-gamma.png" : "-sigma-gamma.png");
    const Symbols labels = symbolsFor(t.model.law);
    // The guide: the paper's exponent where it gives one (linear law), else the fitted one.
    const std::optional<double> paper_exponent = pi ? m_a.paper.beta : m_a.paper.alpha;
    const Exponent& fitted = pi ? m_a.critical.beta : m_a.critical.alpha;
    const bool have_guide = paper_exponent || m_a.critical.found;
    const double exponent = paper_exponent ? *paper_exponent : fitted.value;
    const std::string guide_title =
        paper_exponent ? std::string(pi ? "Γ^{4/7}" : "Γ^{5/7}")
                       : std::string("Γ^{") + fmt("%.2f", exponent) + "} (fitted at ν_c)";
    const std::string sym = pi ? "Π" : "Σ";
    std::ostringstream s;
    s << preamble(png, describe(t.model) + ": " + sym + " against Γ (paper Fig. " +
                           (pi ? "3" : "2") + ")");
    Range x, y;
    for (const StatePoint& p : t.points)
        x.add(p.gamma), y.add(pi ? p.pi.value : p.sigma.value);
    s << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
      << "set xlabel \"" << labels.gamma << "\"\nset ylabel \"" << (pi ? labels.pi : labels.sigma)
      << "\""
      << "\nset xrange " << x.logRange(1.5) << "\nset yrange " << y.logRange(2.0) << "\n"
      << "set key title 'ν'\nnus = \"" << nuList(t) << "\"\n";
    // The guide line passes below the curve nearest nu_c at the smallest Gamma.
    double amp = NAN;
    if (!t.points.empty()) {
        double ref_nu = t.nus().front();
        if (m_a.critical.found)
            for (double nu : t.nus())
                if (std::abs(nu - m_a.critical.nu_c) < std::abs(ref_nu - m_a.critical.nu_c))
                    ref_nu = nu;
        const auto at = t.atNu(ref_nu);
        if (!at.empty()) {
            const double v = pi ? at.front().pi.value : at.front().sigma.value;
            amp = 0.5 * v / std::pow(at.front().gamma, exponent);
        }
    }
    const int col = pi ? 5 : 3;
    s << "plot for [i=1:words(nus)] '" << m_slug << "-flow-curves.csv' skip 1 using 2:(abs($1-"
      << "real(word(nus,i)))<1e-9 ? $" << col << " : NaN):" << col + 1
      << " with yerrorlines lw 1.5 pt (i%13+1) ps 0.9 lc rgb word(colours,i) title word(nus,i)";
    if (have_guide && std::isfinite(amp))
        s << ", \\\n     " << fmt("%.10g", amp) << "*x**(" << fmt("%.10g", exponent)
          << ") with lines lw 3 lc rgb 'black' title '" << guide_title << "'";
    if (pi)
        for (double i_const : {1e-3, 1e-2, 1e-1, 1.0})
            s << ", \\\n     (x/" << g(i_const)
              << ")**2 with lines dt 2 lw 1 lc rgb '#777777' title 'I = " << decade(i_const) << "'";
    s << "\n";
    return "colours = \"" + colourWords(t.nus().size()) + "\"\n" + s.str();
}

std::string ModelReport::energyScript() const {
    const EnergyBalance& e = m_a.energy;
    const std::string png = m_slug + "-energy-balance.png";
    std::ostringstream s;
    s << preamble(png, describe(m_a.table.model) + ": energy balance (paper Fig. 4)");
    Range x;
    for (const EnergyBalancePoint& p : e.points)
        x.add(p.work), x.add(p.haff);
    const std::string nus = numberWords(e.fit_nus), colours = colourWords(e.fit_nus.size());
    s << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n"
      << "set xlabel 'ΣΓ'\nset ylabel 'ν (T/ka^2)^{3/2}'\nset xrange " << x.logRange(2.0)
      << "\nset yrange " << x.logRange(2.0) << "\nset key title 'ν'\nnus = \"" << nus
      << "\"\ncolours = \"" << colours << "\"\n"
      << "plot for [i=1:words(nus)] '" << m_slug
      << "-energy-balance.csv' skip 1 using 3:(abs($1-real(word(nus,i)))<1e-9 ? $5 : NaN):4:6 "
         "with xyerrorbars pt (i%13+1) lc rgb word(colours,i) title word(nus,i), \\\n"
      << "     x with lines lw 2 lc rgb 'black' title 'ν T^{3/2} = ΣΓ (Eq. 7)'";
    if (e.found)
        s << ", \\\n     " << fmt("%.10g", e.prefactor) << "*x**" << fmt("%.10g", e.exponent)
          << " with lines dt 2 lw 2 lc rgb '#d62728' title 'fit: (ΣΓ)^{" << fmt("%.2f", e.exponent)
          << "}'";
    s << "\n";
    return s.str();
}

std::string ModelReport::frictionScript() const {
    const std::string png = m_slug + "-friction.png";
    std::ostringstream s;
    s << preamble(png, describe(m_a.table.model) +
                           ": σ/p against I at constant Π, by inversion (paper Fig. 1)");
    Range x, y;
    for (const InversionPoint& p : m_a.inversion)
        if (p.status == InversionStatus::Ok) x.add(p.inertial), y.add(p.friction);
    for (const DirectComparison& d : m_a.direct)
        x.add(d.inertial.value), y.add(d.friction.value);
    const std::string pis = numberWords(m_a.pressures), colours = colourWords(m_a.pressures.size());
    s << "set logscale xy\nset format x '10^{%L}'\nset xlabel 'I = Γ/Π^{1/2}'\n"
      << "set ylabel 'σ/p'\nset xrange " << x.logRange(2.0) << "\nset yrange " << y.logRange(1.5)
      << "\nset key title 'Π (inversion)'\npis = \"" << pis << "\"\ncolours = \"" << colours
      << "\"\n";
    if (y.valid()) s << narrowLogTics("y", y.lo / 1.5, y.hi * 1.5);
    s << "plot for [i=1:words(pis)] '" << m_slug
      << "-inversion.csv' skip 1 using 6:(abs($1-real(word(pis,i)))<1e-9*real(word(pis,i)) && "
         "strcol(3) eq 'ok' ? $8 : NaN):9 with yerrorlines lw 1.5 pt (i%13+1) lc rgb "
         "word(colours,i) title word(pis,i).' inverted'";
    if (!m_a.direct.empty())
        s << ", \\\n     for [i=1:words(pis)] '" << m_slug
          << "-direct.csv' skip 1 using 9:(abs($1-real(word(pis,i)))<1e-9*real(word(pis,i)) ? "
             "$11 : NaN):10:12 with xyerrorbars pt 5 ps 1.3 lc rgb word(colours,i) title "
             "word(pis,i).' direct'";
    if (y.valid() && x.valid()) {
        const double amp = std::sqrt(y.lo * y.hi) / std::pow(std::sqrt(x.lo * x.hi), 0.2);
        s << ", \\\n     " << fmt("%.10g", amp * 0.8)
          << "*x**0.2 with lines lw 3 lc rgb 'black' title 'I^{1/5}'";
    }
    for (std::size_t i = 0; i < m_a.friction_fits.size(); ++i) {
        const FrictionFit& f = m_a.friction_fits[i];
        if (!f.found) continue;
        s << ", \\\n     (x>=" << g(f.i_min) << " && x<=" << g(f.i_max) << ") ? "
          << fmt("%.10g", f.prefactor) << "*x**" << fmt("%.10g", f.phi)
          << " : NaN with lines dt 2 lw 2 lc rgb '" << colour(i)
          << "' title 'fit Π = " << g(f.pi_target) << ": φ = " << fmt("%.3f", f.phi) << "'";
    }
    s << "\n";
    return s.str();
}

std::string ModelReport::criticalScript() const {
    const CriticalPoint& c = m_a.critical;
    const std::string png = m_slug + "-nu-c.png";
    std::ostringstream s;
    s << preamble(png, describe(m_a.table.model) + ": curvature of the flow curves, Γ " +
                           g(c.gamma_lo) + " .. " + g(c.gamma_hi));
    s << "set xlabel 'ν'\nset ylabel 'd^2 ln y / d(ln Γ)^2'\nset key title ''\n"
         "set xzeroaxis lt -1\n";
    if (c.found)
        s << "set object 1 rect from " << fmt("%.10g", c.nu_c - c.nu_c_err) << ", graph 0 to "
          << fmt("%.10g", c.nu_c + c.nu_c_err)
          << ", graph 1 fc rgb '#dddddd' fs solid 0.6 noborder behind\n"
          << "set arrow 1 from " << fmt("%.10g", c.nu_c) << ", graph 0 to " << fmt("%.10g", c.nu_c)
          << ", graph 1 nohead lw 2 lc rgb 'black'\n"
          << "set label 1 'ν_c = " << pm(c.nu_c, c.nu_c_err) << "' at " << fmt("%.10g", c.nu_c)
          << ", graph 0.93 offset 1,0\n";
    s << "plot '" << m_slug << "-nu-c.csv' skip 1 using 1:3:4 with yerrorlines lw 1.5 pt 7 lc rgb '"
      << colour(0) << "' title 'y = Σ', '' skip 1 using 1:8:9 with yerrorlines lw 1.5 pt 5 lc rgb '"
      << colour(1) << "' title 'y = Π'\n";
    return s.str();
}

std::vector<std::pair<std::filesystem::path, std::filesystem::path>> ModelReport::writeScripts() {
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> out;
    auto put = [&](const std::string& name, const std::string& text) {
        const std::filesystem::path gp = file(name + ".gp");
        writeFileAtomically(gp, text);
        out.emplace_back(gp, file(name + ".png"));
    };
    // A figure without data would be an empty plot (and a gnuplot error): none is written.
    if (!m_a.table.points.empty()) {
        put("sigma-gamma", flowCurveScript(false));
        put("pi-gamma", flowCurveScript(true));
    }
    if (!m_a.energy.points.empty()) put("energy-balance", energyScript());
    if (!m_a.direct.empty() ||
        std::any_of(m_a.inversion.begin(), m_a.inversion.end(),
                    [](const auto& p) { return p.status == InversionStatus::Ok; }))
        put("friction", frictionScript());
    if (!m_a.critical.sigma_shapes.empty() || !m_a.critical.pi_shapes.empty())
        put("nu-c", criticalScript());
    return out;
}

std::string ModelReport::markdown(const std::vector<std::filesystem::path>& figures) const {
    const ModelAnalysis& a = m_a;
    const CriticalPoint& c = a.critical;
    std::ostringstream s;
    double strain = 0.0;
    int runs = 0;
    for (const StatePoint& p : a.table.points)
        strain += p.strain, runs += p.runs;
    s << "## " << describe(a.table.model) << "\n\n"
      << a.table.points.size() << " state points (" << a.table.nus().size() << " ν × "
      << a.table.gammas().size() << " Γ), " << runs << " runs, production strain " << g(strain)
      << " in all. Campaigns: ";
    for (std::size_t i = 0; i < a.table.campaigns.size(); ++i)
        s << (i ? ", " : "") << a.table.campaigns[i];
    s << ". Window for ν_c and the exponents: " << g(c.gamma_lo) << " ≤ Γ ≤ " << g(c.gamma_hi)
      << ".\n\n";
    s << "| quantity | jamsweep | paper | ours − paper |\n|---|---|---|---|\n";
    for (const ComparisonRow& r : comparisonRows(a))
        s << "| " << r.quantity << " | " << r.ours << " | " << r.paper << " | " << r.deviation
          << " |\n";
    s << "\n";

    if (a.windows.size() > 1) {
        s << "Window dependence: the same fits over two decades of Γ from each measured Γ (the "
             "exponents are defined as Γ → 0, so the slowest window is the one to compare; the "
             "drift shows how far the fast windows are from that limit):\n\n"
             "| window | ν_c (from Σ; from Π) | α | β | φ |\n|---|---|---|---|---|\n";
        for (const CriticalPoint& w : a.windows) {
            s << "| " << g(w.gamma_lo) << " … " << g(w.gamma_hi) << " | ";
            if (!w.found) {
                s << "not found: " << w.problem << " | | | |\n";
                continue;
            }
            s << pm(w.nu_c, w.nu_c_err) << " ("
              << (w.from_sigma.found ? pm(w.from_sigma.nu, w.from_sigma.nu_err) : "none") << "; "
              << (w.from_pi.found ? pm(w.from_pi.nu, w.from_pi.nu_err) : "none") << ") | "
              << (w.alpha.found ? pm(w.alpha.value, w.alpha.error) : "—") << " | "
              << (w.beta.found ? pm(w.beta.value, w.beta.error) : "—") << " | "
              << pm(w.phi, w.phi_err) << " |\n";
        }
        s << "\n";
    }

    const auto bad = a.imprecise();
    s << "Precision: " << bad.size() << " of " << a.table.points.size()
      << " state points have a relative error of Σ or Π above 3%";
    if (!bad.empty()) {
        s << ":";
        std::size_t shown = 0;
        for (const StatePoint* p : bad) {
            if (shown++ == 12) {
                s << " …";
                break;
            }
            // Errors fall as 1/sqrt(runs): the runs in all that would bring the larger to 3%.
            const double rel = std::max(p->sigma.error / p->sigma.value, p->pi.error / p->pi.value);
            const int needed =
                static_cast<int>(std::ceil(p->runs * (rel / 0.03) * (rel / 0.03) - 1e-9));
            s << " (ν " << g(p->nu) << ", Γ " << g(p->gamma) << ": Σ "
              << fmt("%.1f%%", 100 * p->sigma.error / p->sigma.value) << ", Π "
              << fmt("%.1f%%", 100 * p->pi.error / p->pi.value) << ", " << p->runs
              << (p->runs == 1 ? " run" : " runs") << "; about " << needed << " for 3%)";
        }
        s << ". The run counts for 3% assume errors fall as 1/√runs and take the errors as they "
             "are; single-run errors that are too small (below) call for more";
    }
    int unconverged = 0, single = 0;
    for (const StatePoint& p : a.table.points) {
        unconverged += p.unconverged_runs;
        single += p.runs == 1 ? 1 : 0;
    }
    s << ".\n\nError bars: " << unconverged << " of " << runs
      << " runs have an observable whose blocking error did not reach the plateau criterion "
         "(stored as `errors_converged = 0`; such an error is a lower bound), and "
      << single << " of " << a.table.points.size()
      << " state points rest on a single run, so no seed scatter checks them. With 16 seeds, "
         "single-run blocking errors were measured to be 1.1 to 1.4 times too small for the "
         "linear law at N = 1728, Γ = 10⁻³ and production strain 10 (docs/analysis.md).";
    s << "\n\nInversion: ";
    for (std::size_t k = 0; k < a.pressures.size(); ++k) {
        std::map<InversionStatus, int> count;
        int total = 0;
        for (const InversionPoint& p : a.inversion)
            if (p.pi_target == a.pressures[k]) ++total, ++count[p.status];
        s << (k ? "; " : "") << "Π = " << g(a.pressures[k]) << ": " << count[InversionStatus::Ok]
          << " of " << total << " Γ values inverted";
        for (const auto& [status, n] : count)
            if (status != InversionStatus::Ok && n > 0) s << ", " << n << " " << statusName(status);
    }
    if (a.pressures.empty()) s << "no target pressures";
    s << " (the status of each is in `" << m_slug
      << "-inversion.csv`; nothing is extrapolated).\n\n";
    if (!a.direct.empty()) {
        s << "Direct constant-pressure runs against the inversion (deviation in units of the "
             "combined error):\n\n| Π* | Γ | I | ν direct | ν inverted | dev | σ/p direct | σ/p "
             "inverted | dev |\n|---|---|---|---|---|---|---|---|---|\n";
        for (const DirectComparison& d : a.direct) {
            s << "| " << g(d.direct.pi_target) << " | " << g(d.direct.gamma) << " | "
              << fmt("%.3g", d.inertial.value) << " | " << pm(d.direct.nu.value, d.direct.nu.error)
              << " | ";
            if (d.compared)
                s << pm(d.inverted.nu, d.inverted.nu_err) << " | " << fmt("%+.1fσ", d.nu_deviation)
                  << " | " << pm(d.friction.value, d.friction.error) << " | "
                  << pm(d.inverted.friction, d.inverted.friction_err) << " | "
                  << fmt("%+.1fσ", d.friction_deviation) << " |\n";
            else
                s << d.note << " | | " << pm(d.friction.value, d.friction.error) << " | | |\n";
        }
        s << "\n";
    }
    for (const std::filesystem::path& f : figures)
        s << "![" << f.stem().string() << "](" << f.filename().string() << ")\n\n";
    s << "Data: `" << m_slug << "-flow-curves.csv`, `" << m_slug << "-nu-c.csv`, `" << m_slug
      << "-windows.csv`, `" << m_slug << "-energy-balance.csv`, `" << m_slug << "-inversion.csv`, `"
      << m_slug << "-friction-fits.csv`"
      << (a.direct.empty() ? "" : ", `" + m_slug + "-direct.csv`") << "; figure scripts `" << m_slug
      << "-*.gp`.\n\n";
    return s.str();
}

} // namespace

ReportSummary writeReport(const ReportOptions& options) {
    if (options.out_dir.empty()) throw Error(ErrorCode::InvalidInput, "out: give a directory");
    std::error_code ec;
    if (std::filesystem::exists(options.out_dir, ec) &&
        !std::filesystem::is_directory(options.out_dir, ec))
        throw Error(ErrorCode::InvalidInput,
                    "out: " + options.out_dir.string() + " exists and is not a directory");
    validate(options.analysis);
    std::string names;
    for (const auto& db : options.databases)
        names += (names.empty() ? "`" : ", `") + db.filename().string() + "`";
    const std::vector<ModelAnalysis> analyses =
        analyse(readResults(options.databases, options.analysis.campaign), options.analysis,
                options.databases.size() == 1 ? options.databases[0].string() : "the databases");
    std::filesystem::create_directories(options.out_dir, ec);
    if (ec)
        throw Error(ErrorCode::Storage,
                    "out: cannot create " + options.out_dir.string() + ": " + ec.message());
    ReportSummary summary;
    const GnuplotProbe probe = findGnuplot(options.gnuplot);
    summary.gnuplot_problem = probe.problem;
    std::ostringstream md;
    md << "# jamsweep report\n\n"
       << (options.databases.size() == 1 ? "Database " : "Databases ") << names << ", written "
       << utcNow("%Y-%m-%d %H:%M UTC") << " by jamsweep " << options.code_version
       << ". The paper: Hatano, Otsuki & Sasa, J. Phys. Soc. Jpn. 76, 023001 (2007). Errors are "
          "one standard error; `ours − paper` is the difference in units of our error. "
          "docs/analysis.md gives the methods.\n\n";
    md << comparisonSummary(analyses);
    if (!probe.program)
        md << "**No figures:** " << probe.problem << ". The data and the gnuplot scripts are "
           << "written; run the scripts once gnuplot is installed.\n\n";
    std::vector<std::string> failed;
    for (const ModelAnalysis& a : analyses) {
        ModelReport r(a, modelSlug(a.table.model, analyses), options.out_dir);
        const auto data = r.writeData();
        summary.data_files.insert(summary.data_files.end(), data.begin(), data.end());
        std::vector<std::filesystem::path> figures;
        for (const auto& [script, png] : r.writeScripts()) {
            summary.data_files.push_back(script);
            if (!probe.program) continue;
            try {
                runGnuplot(*probe.program, script);
                summary.figures.push_back(png);
                figures.push_back(png);
            } catch (const Error& e) {
                // One bad figure does not cost the others, or the report.
                std::error_code ec;
                std::filesystem::remove(png, ec);
                summary.figure_problems.push_back(e.what());
                failed.push_back(e.what());
            }
        }
        md << r.markdown(figures);
        for (const std::string& f : failed)
            md << "**Figure not drawn:** " << f << "\n\n";
        failed.clear();
    }
    const std::filesystem::path report = options.out_dir / "report.md";
    writeFileAtomically(report, md.str());
    summary.data_files.push_back(report);
    return summary;
}

} // namespace jamsweep::analysis
