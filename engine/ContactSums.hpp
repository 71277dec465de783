#pragma once
// What the pair loop sums over the contacts of one force pass, for the observables and the
// checkpoints (which store a sample's sums without needing the loop itself).
#include <array>
#include <cstdint>

namespace jamsweep {

struct ContactSums {
    // sum over pairs of r_ij,a F_ij,b, symmetric for central forces: xx, yy, zz, xy, xz, yz [k a^2]
    std::array<double, 6> virial{};
    std::uint64_t contacts = 0;
    double dissipation = 0.0;    // sum of eta v_n^2, the dashpots' power [k a^2 sqrt(k/m)]
    double elastic_energy = 0.0; // [k a^2]
};

} // namespace jamsweep
