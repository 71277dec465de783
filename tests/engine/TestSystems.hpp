#pragma once
// Small systems shared by the engine tests.
#include <cmath>
#include <utility>

#include "engine/Packing.hpp"
#include "engine/Random.hpp"
#include "engine/Simulation.hpp"

namespace jamsweep::test {

// Two spheres on a head-on course along x in a large, unsheared box.
inline std::pair<ParticleState, LeesEdwardsBox> headOnPair(double radius, double speed) {
    ParticleState s;
    s.resize(2);
    const double side = 20.0;
    s.radius = {radius, radius};
    s.x = {10.0 - radius - 0.05, 10.0 + radius + 0.05};
    s.y = {10.0, 10.0};
    s.z = {10.0, 10.0};
    s.vx = {0.5 * speed, -0.5 * speed};
    return {s, LeesEdwardsBox(side, side, side, 0.0)};
}

// A relaxed random packing of the paper's mixture, at rest, in an unsheared box.
inline std::pair<ParticleState, LeesEdwardsBox>
relaxedPacking(std::size_t n, double nu, std::uint64_t seed,
               ContactLawKind law = ContactLawKind::Linear) {
    ParticleState s;
    const LeesEdwardsBox box = placeRandomly(s, n, nu, seed);
    relaxOverlaps(makeContactLaw(law, 0.0), s, box);
    return {s, box};
}

// Adds random velocities of rms component `scale`, with zero total momentum.
inline void addRandomVelocities(ParticleState& s, double scale, std::uint64_t seed) {
    Random rng(seed);
    double mx = 0, my = 0, mz = 0;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        s.vx[i] += scale * std::sqrt(3.0) * (2.0 * rng.uniform() - 1.0);
        s.vy[i] += scale * std::sqrt(3.0) * (2.0 * rng.uniform() - 1.0);
        s.vz[i] += scale * std::sqrt(3.0) * (2.0 * rng.uniform() - 1.0);
        mx += s.vx[i], my += s.vy[i], mz += s.vz[i];
    }
    for (std::size_t i = 0; i < n; ++i)
        s.vx[i] -= mx / n, s.vy[i] -= my / n, s.vz[i] -= mz / n;
}

inline double kineticEnergy(const ParticleState& s) {
    double k = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        k += 0.5 * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    return k;
}

} // namespace jamsweep::test
