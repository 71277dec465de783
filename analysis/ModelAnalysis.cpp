#include "analysis/ModelAnalysis.hpp"
#include "analysis/NumberText.hpp"
#include "engine/ContactLaw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace jamsweep::analysis {

namespace {

[[noreturn]] void invalid(const std::string& what) {
    throw Error(ErrorCode::InvalidInput, what);
}

std::string fmt(double v) {
    return numberText(v, "%g");
}

} // namespace

std::vector<const StatePoint*> ModelAnalysis::imprecise(double limit) const {
    std::vector<const StatePoint*> out;
    for (const StatePoint& p : table.points)
        if (!(std::abs(p.sigma.error / p.sigma.value) <= limit) ||
            !(std::abs(p.pi.error / p.pi.value) <= limit))
            out.push_back(&p);
    return out;
}

void validate(const AnalysisOptions& o) {
    if (!o.law.empty()) parseLaw(o.law); // names the laws there are
    for (double p : o.pressures)
        if (!(std::isfinite(p) && p > 0.0))
            invalid("pi: a target pressure must be > 0, got " + fmt(p));
    if (!(std::isfinite(o.i_min) && o.i_min > 0.0))
        invalid("i-min: must be > 0, got " + fmt(o.i_min));
    if (!(std::isfinite(o.i_max) && o.i_max > o.i_min))
        invalid("i-max: must be above i-min (" + fmt(o.i_min) + "), got " + fmt(o.i_max));
    if (o.critical.gamma_max &&
        !(std::isfinite(*o.critical.gamma_max) && *o.critical.gamma_max > 0))
        invalid("gamma-max: must be > 0, got " + fmt(*o.critical.gamma_max));
    if (o.critical.gamma_min &&
        !(std::isfinite(*o.critical.gamma_min) && *o.critical.gamma_min > 0))
        invalid("gamma-min: must be > 0, got " + fmt(*o.critical.gamma_min));
    if (o.critical.gamma_min && o.critical.gamma_max &&
        !(*o.critical.gamma_max > *o.critical.gamma_min))
        invalid("gamma-max: must be above gamma-min (" + fmt(*o.critical.gamma_min) + "), got " +
                fmt(*o.critical.gamma_max));
}

std::vector<ModelAnalysis> analyse(const std::vector<ResultRecord>& all_records,
                                   const AnalysisOptions& options, const std::string& source) {
    validate(options);
    if (all_records.empty())
        invalid("db: " + source + " holds no finished results" +
                (options.campaign.empty() ? std::string() : " for campaign " + options.campaign));
    std::vector<ResultRecord> records;
    std::vector<std::string> laws; // the laws there are, for the message
    for (const ResultRecord& r : all_records) {
        if (std::find(laws.begin(), laws.end(), r.law) == laws.end()) laws.push_back(r.law);
        if (options.law.empty() || r.law == options.law) records.push_back(r);
    }
    if (records.empty()) {
        std::string held;
        for (const std::string& l : laws)
            held += (held.empty() ? "" : ", ") + l;
        const std::string of_campaign =
            options.campaign.empty() ? std::string() : " in campaign " + options.campaign;
        invalid("law: " + source + " holds no finished results of the " + options.law + " law" +
                of_campaign + " (it holds " + held + (of_campaign.empty() ? "" : " there") + ")");
    }
    std::vector<ModelAnalysis> out;
    for (ModelTable& t : buildModelTables(records)) {
        ModelAnalysis a;
        a.table = std::move(t);
        a.paper = paperValues(a.table.model.law);
        a.critical = findCriticalPoint(a.table, options.critical);
        const std::vector<double> gammas = a.table.gammas();
        for (double lo : gammas) {
            const auto in_window = std::count_if(gammas.begin(), gammas.end(), [&](double g) {
                return inWindow(g, lo, 100.0 * lo);
            });
            if (in_window < 3) continue; // a sparse stretch; later windows may hold more
            CriticalPointOptions w = options.critical;
            w.gamma_min = lo;
            w.gamma_max = std::min(100.0 * lo, gammas.back()); // the measured end, as labelled
            a.windows.push_back(findCriticalPoint(a.table, w));
        }
        // nu_c as soon as a crossing gave it, even where alpha or beta then failed.
        const bool have_nu_c =
            a.critical.found || a.critical.from_sigma.found || a.critical.from_pi.found;
        a.energy = energyBalance(a.table,
                                 have_nu_c ? std::optional<double>(a.critical.nu_c) : std::nullopt);
        if (options.invert && !options.pressures.empty()) a.pressures = options.pressures;
        if (options.invert && options.pressures.empty()) {
            a.pressures = a.paper.pressures;
            for (const DirectPoint& d : a.table.direct)
                if (std::none_of(a.pressures.begin(), a.pressures.end(),
                                 [&](double p) { return sameGridValue(p, d.pi_target); }))
                    a.pressures.push_back(d.pi_target);
        }
        for (double pi : a.pressures) {
            const std::vector<InversionPoint> inv = invertAtPressure(a.table, pi);
            a.inversion.insert(a.inversion.end(), inv.begin(), inv.end());
            a.friction_fits.push_back(fitFriction(inv, pi, options.i_min, options.i_max));
        }
        if (options.invert) a.direct = compareDirect(a.table.direct, a.inversion);
        out.push_back(std::move(a));
    }
    return out;
}

std::string modelSlug(const ModelKey& model, const std::vector<ModelAnalysis>& all) {
    int same_law = 0;
    for (const ModelAnalysis& a : all)
        same_law += a.table.model.law == model.law;
    if (same_law <= 1) return model.law;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s-n%lld-eta%g-dt%g", model.law.c_str(),
                  static_cast<long long>(model.n), model.eta, model.dt);
    return buf;
}

} // namespace jamsweep::analysis
