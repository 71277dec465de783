#pragma once
// The pair loop, written once for every contact law. Law is a value type with elasticForce(),
// elasticEnergy() and eta(); Observe adds the virial, contact count, dissipation and elastic
// energy, which are only needed on sampling steps. The dashpot uses the velocities (ux, uy, uz),
// which the integrator may predict (see Simulation.cpp); by default the state's own.
//
// The contact itself is one inline kernel, contactForce(); it runs over the list's pairs inside
// the box (no image arithmetic) and over its pairs through a face (fixed image shifts).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/ContactSums.hpp"
#include "engine/LeesEdwardsBox.hpp"
#include "engine/NeighbourList.hpp"
#include "engine/ParticleState.hpp"

namespace jamsweep {

// Single-precision copy of positions and radii for the pair loop's first pass (see below).
struct PackedPosition {
    float x, y, z, r;
};
using PackedPositions = std::vector<PackedPosition>;

namespace detail {

struct PairSums {
    double wxx = 0, wyy = 0, wzz = 0, wxy = 0, wxz = 0, wyz = 0, diss = 0, energy = 0;
    std::uint64_t contacts = 0;
};

// Force on i from j for separation d = r_i - r_j and relative velocity dv; false if apart.
template <class Law, bool Observe>
inline bool contactForce(const Law& law, double eta, double rsum, double dx, double dy, double dz,
                         double dvx, double dvy, double dvz, double& fx, double& fy, double& fz,
                         PairSums& sums) {
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= rsum * rsum || r2 == 0.0) return false;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double delta = rsum - r;
    const double vn = (dvx * dx + dvy * dy + dvz * dz) * inv_r;
    const double f_over_r = (law.elasticForce(delta, rsum) - eta * vn) * inv_r;
    fx = f_over_r * dx, fy = f_over_r * dy, fz = f_over_r * dz;
    if constexpr (Observe) {
        sums.wxx += dx * fx, sums.wyy += dy * fy, sums.wzz += dz * fz;
        sums.wxy += dx * fy, sums.wxz += dx * fz, sums.wyz += dy * fz;
        sums.diss += eta * vn * vn;
        sums.energy += law.elasticEnergy(delta, rsum);
        ++sums.contacts;
    }
    return true;
}

} // namespace detail

// With `packed`, the pairs inside the box go through two passes: a single-precision filter over
// 16-byte packed positions picks the pairs that may touch (with a 1e-3 a margin, far above the
// float rounding of ~1e-5 a, so no contact is lost), and the exact double-precision kernel runs
// on those. Large systems spend their time waiting for memory in the pair loop, and the packed
// copy is a quarter of the bytes: at N = 27648 the loop is about 1.5 times faster; at N = 1728,
// where everything fits the L1 cache, it is slower, so the engine uses it for large N only.
template <class Law, bool Observe>
void computeContactForces(const Law& law, ParticleState& s, const LeesEdwardsBox& box,
                          const NeighbourList& list, ContactSums* sums, const double* ux,
                          const double* uy, const double* uz, PackedPositions* packed = nullptr) {
    const std::size_t n = s.size();
    const double* __restrict x = s.x.data();
    const double* __restrict y = s.y.data();
    const double* __restrict z = s.z.data();
    const double* __restrict vx = ux;
    const double* __restrict vy = uy;
    const double* __restrict vz = uz;
    const double* __restrict rad = s.radius.data();
    double* __restrict fx = s.fx.data();
    double* __restrict fy = s.fy.data();
    double* __restrict fz = s.fz.data();
    for (std::size_t i = 0; i < n; ++i)
        fx[i] = fy[i] = fz[i] = 0.0;
    const double eta = law.eta();
    detail::PairSums acc;

    // Pairs inside the box.
    const std::uint32_t* __restrict start = list.start().data();
    const std::uint32_t* __restrict nb = list.neighbours().data();
    if (packed) {
        packed->resize(n);
        PackedPosition* __restrict p4 = packed->data();
        for (std::size_t i = 0; i < n; ++i)
            p4[i] = {static_cast<float>(x[i]), static_cast<float>(y[i]), static_cast<float>(z[i]),
                     static_cast<float>(rad[i]) + 0.5e-3f};
        constexpr std::uint32_t kBatch = 64;
        std::uint32_t maybe[kBatch];
        for (std::size_t i = 0; i < n; ++i) {
            const PackedPosition pi = p4[i];
            const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
            const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
            double fxi = 0, fyi = 0, fzi = 0;
            for (std::uint32_t k0 = start[i]; k0 < start[i + 1]; k0 += kBatch) {
                const std::uint32_t k1 = std::min(k0 + kBatch, start[i + 1]);
                std::uint32_t m = 0;
                for (std::uint32_t k = k0; k < k1; ++k) {
                    const std::uint32_t j = nb[k];
                    const PackedPosition pj = p4[j];
                    const float dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
                    const float rs = pi.r + pj.r;
                    maybe[m] = j;
                    m += dx * dx + dy * dy + dz * dz < rs * rs;
                }
                for (std::uint32_t c = 0; c < m; ++c) {
                    const std::uint32_t j = maybe[c];
                    double fxij = 0, fyij = 0, fzij = 0;
                    if (!detail::contactForce<Law, Observe>(
                            law, eta, ri + rad[j], xi - x[j], yi - y[j], zi - z[j], vxi - vx[j],
                            vyi - vy[j], vzi - vz[j], fxij, fyij, fzij, acc))
                        continue;
                    fxi += fxij, fyi += fyij, fzi += fzij;
                    fx[j] -= fxij, fy[j] -= fyij, fz[j] -= fzij;
                }
            }
            fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
        }
    }
    for (std::size_t i = 0; i < (packed ? 0 : n); ++i) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
        const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
        double fxi = 0, fyi = 0, fzi = 0;
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            const std::uint32_t j = nb[k];
            double fxij, fyij, fzij;
            if (!detail::contactForce<Law, Observe>(law, eta, ri + rad[j], xi - x[j], yi - y[j],
                                                    zi - z[j], vxi - vx[j], vyi - vy[j],
                                                    vzi - vz[j], fxij, fyij, fzij, acc))
                continue;
            fxi += fxij, fyi += fyij, fzi += fzij;
            fx[j] -= fxij, fy[j] -= fyij, fz[j] -= fzij;
        }
        fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
    }

    // Pairs through a face: the image of j is shifted by (nz offset + nx Lx, ny Ly, nz Lz) and
    // moves faster by nz gamma Lz along x.
    const double offset = NeighbourList::continuousOffset(box, list.offsetAtBuild());
    const double lx = box.lx(), ly = box.ly(), lz = box.lz(), vshift = box.imageVelocity();
    for (const ImagePair& p : list.imagePairs()) {
        const std::uint32_t i = p.i, j = p.j;
        const double dx = x[i] - x[j] - (p.nz * offset + p.nx * lx);
        const double dy = y[i] - y[j] - p.ny * ly;
        const double dz = z[i] - z[j] - p.nz * lz;
        double fxij, fyij, fzij;
        if (!detail::contactForce<Law, Observe>(law, eta, rad[i] + rad[j], dx, dy, dz,
                                                vx[i] - vx[j] - p.nz * vshift, vy[i] - vy[j],
                                                vz[i] - vz[j], fxij, fyij, fzij, acc))
            continue;
        fx[i] += fxij, fy[i] += fyij, fz[i] += fzij;
        fx[j] -= fxij, fy[j] -= fyij, fz[j] -= fzij;
    }

    if constexpr (Observe) {
        sums->virial = {acc.wxx, acc.wyy, acc.wzz, acc.wxy, acc.wxz, acc.wyz};
        sums->contacts = acc.contacts;
        sums->dissipation = acc.diss;
        sums->elastic_energy = acc.energy;
    } else {
        (void)sums;
    }
}

template <class Law, bool Observe>
void computeContactForces(const Law& law, ParticleState& s, const LeesEdwardsBox& box,
                          const NeighbourList& list, ContactSums* sums) {
    computeContactForces<Law, Observe>(law, s, box, list, sums, s.vx.data(), s.vy.data(),
                                       s.vz.data());
}

} // namespace jamsweep
