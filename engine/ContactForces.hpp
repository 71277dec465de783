#pragma once
// The pair loop, written once for every contact law. Law is a value type with elasticForce(),
// elasticEnergy() and eta(); Observe adds the virial, contact count, dissipation and elastic
// energy, which are only needed on sampling steps. The dashpot uses the velocities (ux, uy, uz),
// which the integrator may predict (see Simulation.cpp); by default the state's own.
#include <array>
#include <cmath>
#include <cstdint>

#include "engine/LeesEdwardsBox.hpp"
#include "engine/NeighbourList.hpp"
#include "engine/ParticleState.hpp"

namespace jamsweep {

struct ContactSums {
    // sum over pairs of r_ij,a F_ij,b, symmetric for central forces: xx, yy, zz, xy, xz, yz [k a^2]
    std::array<double, 6> virial{};
    std::uint64_t contacts = 0;
    double dissipation = 0.0;    // sum of eta v_n^2, the dashpots' power [k a^2 sqrt(k/m)]
    double elastic_energy = 0.0; // [k a^2]
};

template <class Law, bool Observe>
void computeContactForces(const Law& law, ParticleState& s, const LeesEdwardsBox& box,
                          const NeighbourList& list, ContactSums* sums, const double* ux,
                          const double* uy, const double* uz) {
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
    for (std::size_t i = 0; i < n; ++i) fx[i] = fy[i] = fz[i] = 0.0;

    const double lx = box.lx(), ly = box.ly(), lz = box.lz();
    const double hx = 0.5 * lx, hy = 0.5 * ly, hz = 0.5 * lz;
    const double offset = box.offset(), vshift = box.imageVelocity();
    const double eta = law.eta();
    const std::uint32_t* __restrict start = list.start().data();
    const std::uint32_t* __restrict nb = list.neighbours().data();

    double wxx = 0, wyy = 0, wzz = 0, wxy = 0, wxz = 0, wyz = 0, diss = 0, energy = 0;
    std::uint64_t contacts = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
        const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
        double fxi = 0, fyi = 0, fzi = 0;
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            const std::uint32_t j = nb[k];
            double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
            double dvx = vxi - vx[j];
            // Lees-Edwards nearest image: crossing z moves the image by the offset and its
            // x velocity by gamma Lz.
            if (dz > hz) {
                dz -= lz, dx -= offset, dvx -= vshift;
            } else if (dz < -hz) {
                dz += lz, dx += offset, dvx += vshift;
            }
            if (dx > hx) dx -= lx;
            if (dx > hx) dx -= lx;
            if (dx < -hx) dx += lx;
            if (dx < -hx) dx += lx;
            if (dy > hy) dy -= ly;
            if (dy < -hy) dy += ly;
            const double rsum = ri + rad[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= rsum * rsum || r2 == 0.0) continue;
            const double r = std::sqrt(r2);
            const double inv_r = 1.0 / r;
            const double delta = rsum - r;
            const double vn = (dvx * dx + (vyi - vy[j]) * dy + (vzi - vz[j]) * dz) * inv_r;
            const double fn = law.elasticForce(delta, rsum) - eta * vn;
            const double f_over_r = fn * inv_r;
            const double fxij = f_over_r * dx, fyij = f_over_r * dy, fzij = f_over_r * dz;
            fxi += fxij, fyi += fyij, fzi += fzij;
            fx[j] -= fxij, fy[j] -= fyij, fz[j] -= fzij;
            if constexpr (Observe) {
                wxx += dx * fxij, wyy += dy * fyij, wzz += dz * fzij;
                wxy += dx * fyij, wxz += dx * fzij, wyz += dy * fzij;
                diss += eta * vn * vn;
                energy += law.elasticEnergy(delta, rsum);
                ++contacts;
            }
        }
        fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
    }
    if constexpr (Observe) {
        sums->virial = {wxx, wyy, wzz, wxy, wxz, wyz};
        sums->contacts = contacts;
        sums->dissipation = diss;
        sums->elastic_energy = energy;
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
