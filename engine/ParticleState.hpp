#pragma once
// Particle state as a structure of arrays. All particles have the same mass m = 1, so mass is not
// stored. Positions are put back into the primary box [0, L)^3 at neighbour-list builds; between
// builds they may drift outside it (see docs/engine.md); velocities are lab-frame velocities. The
// engine reorders particles in memory to keep neighbours close; id is each particle's original
// index.
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace jamsweep {

struct ParticleState {
    std::vector<double> x, y, z;    // position [a]
    std::vector<double> vx, vy, vz; // lab-frame velocity [a sqrt(k/m)]
    std::vector<double> fx, fy, fz; // total contact force [k a]
    std::vector<double> radius;     // [a]
    std::vector<std::uint32_t> id;  // original index, 0 .. N-1

    std::size_t size() const noexcept { return x.size(); }

    void resize(std::size_t n) {
        for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius})
            v->assign(n, 0.0);
        id.resize(n);
        std::iota(id.begin(), id.end(), 0u);
    }

    // Index of the particle whose original index is original_id.
    std::size_t indexOf(std::uint32_t original_id) const {
        for (std::size_t i = 0; i < id.size(); ++i)
            if (id[i] == original_id) return i;
        return id.size();
    }
};

} // namespace jamsweep
