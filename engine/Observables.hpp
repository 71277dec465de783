#pragma once
// Instantaneous observables of a sheared packing, in the paper's dimensionless units.
//   P_ab = (1/V) [ sum_i m u_ia u_ib + sum_pairs r_ij,a F_ij,b ],  u = v - gamma (z - Lz/2) e_x
//   Sigma = -P_xz, Pi = P_zz, pressure = tr P / 3, N1 = P_zz - P_xx, N2 = P_yy - P_zz   [k/a]
//   T = (m / 3N) sum_i |u_i|^2   [k a^2],  Z = 2 contacts / N
//   dissipation = (1/V) sum_pairs eta v_n^2, which balances Sigma * Gamma in steady state
#include <array>
#include <optional>
#include <string_view>

#include "engine/ContactForces.hpp"
#include "engine/LeesEdwardsBox.hpp"
#include "engine/Observable.hpp"
#include "engine/ParticleState.hpp"

namespace jamsweep {

inline std::array<double, kObservableCount>
measureObservables(const ParticleState& s, const LeesEdwardsBox& box, const ContactSums& sums) {
    double kxx = 0, kyy = 0, kzz = 0, kxz = 0;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        const double ux = s.vx[i] - box.streamingVelocity(s.z[i]);
        kxx += ux * ux, kyy += s.vy[i] * s.vy[i], kzz += s.vz[i] * s.vz[i], kxz += ux * s.vz[i];
    }
    const double inv_v = 1.0 / box.volume();
    const double pxx = (kxx + sums.virial[0]) * inv_v;
    const double pyy = (kyy + sums.virial[1]) * inv_v;
    const double pzz = (kzz + sums.virial[2]) * inv_v;
    const double pxz = (kxz + sums.virial[4]) * inv_v;
    std::array<double, kObservableCount> v{};
    v[kSigma] = -pxz;
    v[kPi] = pzz;
    v[kPressure] = (pxx + pyy + pzz) / 3.0;
    v[kN1] = pzz - pxx;
    v[kN2] = pyy - pzz;
    v[kTemperature] = (kxx + kyy + kzz) / (3.0 * static_cast<double>(n));
    v[kCoordination] = 2.0 * static_cast<double>(sums.contacts) / static_cast<double>(n);
    v[kDissipation] = sums.dissipation * inv_v;
    v[kElasticEnergy] = sums.elastic_energy / static_cast<double>(n);
    return v;
}

} // namespace jamsweep
