#pragma once
// How the preparation's relaxation ended (engine/Packing.hpp), as the results and run files keep
// it.
namespace jamsweep {

struct RelaxationReport {
    int iterations = 0;
    double max_force = 0.0;   // max |F_i| at the end [k a]
    double max_overlap = 0.0; // max delta at the end [a]
};

} // namespace jamsweep
