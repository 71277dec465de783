#pragma once
// Everything a run needs to continue bit for bit: the store writes it as a checkpoint and the
// engine restores from it. Plain data; the engine's internals stay private.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/Observable.hpp"
#include "engine/ParticleState.hpp"
#include "engine/RelaxationReport.hpp"
#include "engine/SteadyStateStats.hpp"

namespace jamsweep {

// The barostat's state in a constant-pressure run (the box height itself is
// SimulationSnapshot::lz).
struct BarostatSnapshot {
    double rate = 0;        // d ln L_z / dt applied at the next step [sqrt(k/m)]
    double lz_at_build = 0; // L_z at the last list build
    double dilation = 0;    // largest |L_z / lz_at_build - 1| since that build
    std::vector<BlockingAccumulator::Level> nu_stats; // blocking levels of the volume fraction
};

struct SimulationSnapshot {
    ParticleState state; // forces included: the next half kick uses them; positions may lie just
                         // outside the box (they are wrapped at list builds)
    double lx = 0, ly = 0, lz = 0, offset = 0;
    std::uint64_t step = 0;
    std::vector<double> disp_x, disp_y, disp_z; // displacement relative to the flow since the build
    double since_build = 0;
    std::vector<std::uint32_t> list_start, list_neighbours;
    // pairs through a face: (i, j, code) triples, code = (nx+128) | (ny+128) << 8 | (nz+128) << 16
    std::vector<std::uint32_t> list_image_pairs;
    double list_offset_at_build = 0;
    std::uint64_t list_builds = 0;
    std::array<std::vector<BlockingAccumulator::Level>, kObservableCount> stats;
    // co-moments of Sigma and Pi per blocking level (engine/BlockingCovariance.hpp); none in a
    // checkpoint written before they were kept
    std::optional<std::vector<double>> sigma_pi_comoment;
    RelaxationReport preparation;
    double preparation_s = 0, stepping_s = 0;
    std::optional<BarostatSnapshot> barostat; // constant pressure only
};

} // namespace jamsweep
