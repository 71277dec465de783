#include "engine/Packing.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/ContactForces.hpp"
#include "engine/Error.hpp"
#include "engine/NeighbourList.hpp"
#include "engine/Random.hpp"

namespace jamsweep {

double mixtureDiameter(std::size_t i) {
    return 0.7 + 0.1 * static_cast<double>(i % 4);
}

double mixtureSolidVolume(std::size_t n) {
    double v = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        v += M_PI / 6.0 * std::pow(mixtureDiameter(i), 3);
    return v;
}

double cubeSide(std::size_t n, double nu) {
    return std::cbrt(mixtureSolidVolume(n) / nu);
}

LeesEdwardsBox placeRandomly(ParticleState& s, std::size_t n, double nu, std::uint64_t seed) {
    const double side = cubeSide(n, nu);
    LeesEdwardsBox box(side, side, side, 0.0);
    Random rng(seed);
    s.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        s.radius[i] = 0.5 * mixtureDiameter(i);
        s.x[i] = side * rng.uniform();
        s.y[i] = side * rng.uniform();
        s.z[i] = side * rng.uniform();
    }
    return box;
}

namespace {

// The relaxation caps each step, so a particle more than a box length out means a broken state.
void wrapAll(ParticleState& s, const LeesEdwardsBox& box) {
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!box.wrap(s.x[i], s.y[i], s.z[i], s.vx[i]))
            throw Error(ErrorCode::Internal, "preparation: particle " + std::to_string(i) +
                                                 " is more than a box length outside the box");
}

template <class Law>
RelaxationReport fire(const Law& law, ParticleState& s, const LeesEdwardsBox& box,
                      int max_iterations, double force_tolerance) {
    // Standard FIRE parameters; times in sqrt(m/k).
    constexpr int kMinPositive = 5;
    constexpr double kIncrease = 1.1, kDecrease = 0.5, kAlphaStart = 0.1, kAlphaShrink = 0.99;
    constexpr double kDtMax = 0.2, kMaxStep = 0.02; // kMaxStep: displacement cap per iteration [a]
    const std::size_t n = s.size();
    double dt = 0.05, alpha = kAlphaStart;
    int positive = 0;

    double max_radius = 0.0;
    for (double r : s.radius)
        max_radius = std::max(max_radius, r);
    NeighbourList list(max_radius, 0.3);
    list.build(s, box);
    std::vector<double> x0 = s.x, y0 = s.y, z0 = s.z;
    std::fill(s.vx.begin(), s.vx.end(), 0.0);
    std::fill(s.vy.begin(), s.vy.end(), 0.0);
    std::fill(s.vz.begin(), s.vz.end(), 0.0);

    RelaxationReport report;
    for (int it = 0; it < max_iterations; ++it) {
        computeContactForces<Law, false>(law, s, box, list, nullptr);
        double power = 0, vnorm2 = 0, fnorm2 = 0, fmax2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double f2 = s.fx[i] * s.fx[i] + s.fy[i] * s.fy[i] + s.fz[i] * s.fz[i];
            power += s.fx[i] * s.vx[i] + s.fy[i] * s.vy[i] + s.fz[i] * s.vz[i];
            vnorm2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
            fnorm2 += f2;
            fmax2 = std::max(fmax2, f2);
        }
        report.iterations = it;
        report.max_force = std::sqrt(fmax2);
        if (report.max_force < force_tolerance) break;
        if (power > 0.0) {
            const double mix = fnorm2 > 0.0 ? alpha * std::sqrt(vnorm2 / fnorm2) : 0.0;
            for (std::size_t i = 0; i < n; ++i) {
                s.vx[i] = (1.0 - alpha) * s.vx[i] + mix * s.fx[i];
                s.vy[i] = (1.0 - alpha) * s.vy[i] + mix * s.fy[i];
                s.vz[i] = (1.0 - alpha) * s.vz[i] + mix * s.fz[i];
            }
            if (++positive > kMinPositive)
                dt = std::min(dt * kIncrease, kDtMax), alpha *= kAlphaShrink;
        } else {
            positive = 0, dt *= kDecrease, alpha = kAlphaStart;
            std::fill(s.vx.begin(), s.vx.end(), 0.0);
            std::fill(s.vy.begin(), s.vy.end(), 0.0);
            std::fill(s.vz.begin(), s.vz.end(), 0.0);
        }
        double max_moved2 = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            s.vx[i] += dt * s.fx[i], s.vy[i] += dt * s.fy[i], s.vz[i] += dt * s.fz[i];
            double dx = dt * s.vx[i], dy = dt * s.vy[i], dz = dt * s.vz[i];
            const double step2 = dx * dx + dy * dy + dz * dz;
            if (step2 > kMaxStep * kMaxStep) {
                const double scale = kMaxStep / std::sqrt(step2);
                dx *= scale, dy *= scale, dz *= scale;
            }
            s.x[i] += dx, s.y[i] += dy, s.z[i] += dz;
            double ex = s.x[i] - x0[i], ey = s.y[i] - y0[i], ez = s.z[i] - z0[i];
            max_moved2 = std::max(max_moved2, ex * ex + ey * ey + ez * ez);
        }
        if (4.0 * max_moved2 >= list.skin() * list.skin()) {
            wrapAll(s, box); // the list fixes each pair's image: wrap only when rebuilding it
            list.build(s, box);
            x0 = s.x, y0 = s.y, z0 = s.z;
        }
    }
    ContactSums sums;
    computeContactForces<Law, true>(law, s, box, list, &sums);
    // Largest overlap, from a fresh pass over the list: the pairs inside the box and those that
    // touch through a face (a contact is closer than half the box, so its nearest image is the
    // one it touches through).
    const auto overlap = [&](std::size_t i, std::size_t j) {
        double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j], dvx = 0.0;
        box.minimumImage(dx, dy, dz, dvx);
        const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
        report.max_overlap = std::max(report.max_overlap, delta);
    };
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = list.start()[i]; k < list.start()[i + 1]; ++k)
            overlap(i, list.neighbours()[k]);
    for (const ImagePair& p : list.imagePairs())
        overlap(p.i, p.j);
    wrapAll(s, box);
    std::fill(s.vx.begin(), s.vx.end(), 0.0);
    std::fill(s.vy.begin(), s.vy.end(), 0.0);
    std::fill(s.vz.begin(), s.vz.end(), 0.0);
    return report;
}

} // namespace

RelaxationReport relaxOverlaps(const ContactLaw& law, ParticleState& s, const LeesEdwardsBox& box,
                               int max_iterations, double force_tolerance) {
    return std::visit(
        [&](const auto& l) {
            using Law = std::decay_t<decltype(l)>;
            auto p = l.params();
            p.eta = 0.0; // minimise the elastic energy only
            return fire(Law(p), s, box, max_iterations, force_tolerance);
        },
        law);
}

} // namespace jamsweep
