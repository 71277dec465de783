#include "analysis/DirectComparison.hpp"
#include "analysis/NumberText.hpp"

#include <cmath>
#include <cstdio>

namespace jamsweep::analysis {

namespace {

std::string formatPi(double v) {
    return numberText(v, "%g");
}

} // namespace

std::vector<DirectComparison> compareDirect(const std::vector<DirectPoint>& direct,
                                            const std::vector<InversionPoint>& inversion) {
    std::vector<DirectComparison> out;
    for (const DirectPoint& d : direct) {
        DirectComparison c;
        c.direct = d;
        c.friction = d.friction();
        c.inertial = d.inertial();
        c.note = inversion.empty() ? std::string("no constant-volume results to invert")
                                   : "Pi* = " + formatPi(d.pi_target) + " was not inverted";
        for (const InversionPoint& p : inversion)
            if (sameGridValue(p.pi_target, d.pi_target))
                c.note = "no constant-volume results at this Gamma";
        for (const InversionPoint& p : inversion) {
            if (!sameGridValue(p.pi_target, d.pi_target) || !sameGridValue(p.gamma, d.gamma))
                continue;
            c.inverted = p;
            if (p.status != InversionStatus::Ok) {
                c.note = "inversion " + std::string(statusName(p.status)) + ": " + p.note;
                break;
            }
            // A deviation is in units of both errors: without one of them it is no number.
            if (!std::isfinite(d.nu.error) || !std::isfinite(c.friction.error)) {
                c.note = std::isfinite(d.nu.error) ? "the direct run has no error for sigma/p"
                                                   : "the direct run has no error for nu";
                break;
            }
            if (!std::isfinite(p.nu_err) || !std::isfinite(p.friction_err)) {
                c.note = std::isfinite(p.nu_err) ? "the inversion has no error for sigma/p"
                                                 : "the inversion has no error for nu";
                break;
            }
            c.compared = true;
            c.note.clear();
            c.nu_deviation = (d.nu.value - p.nu) / std::hypot(d.nu.error, p.nu_err);
            c.friction_deviation =
                (c.friction.value - p.friction) / std::hypot(c.friction.error, p.friction_err);
            break;
        }
        out.push_back(c);
    }
    return out;
}

} // namespace jamsweep::analysis
