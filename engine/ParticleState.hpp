#pragma once
// Particle state as a structure of arrays. All particles have the same mass m = 1, so mass is not
// stored. Positions live in the primary box [0, L)^3; velocities are lab-frame velocities.
#include <cstddef>
#include <vector>

namespace jamsweep {

struct ParticleState {
    std::vector<double> x, y, z;    // position [a]
    std::vector<double> vx, vy, vz; // lab-frame velocity [a sqrt(k/m)]
    std::vector<double> fx, fy, fz; // total contact force [k a]
    std::vector<double> radius;     // [a]

    std::size_t size() const noexcept { return x.size(); }

    void resize(std::size_t n) {
        for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius})
            v->assign(n, 0.0);
    }
};

} // namespace jamsweep
