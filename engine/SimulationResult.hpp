#pragma once
// What a finished run gives: the estimates of the observables and how the run went. The store
// and the sweep know the engine through this and the snapshot, not through the simulation.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>

#include "engine/Observable.hpp"
#include "engine/RelaxationReport.hpp"
#include "engine/SteadyStateStats.hpp"

namespace jamsweep {

struct SimulationResult {
    std::array<Estimate, kObservableCount> estimates;
    double strain = 0.0;     // production strain averaged over
    std::uint64_t steps = 0; // steps taken, equilibration included
    double wall_s = 0.0;     // preparation plus stepping
    double preparation_s = 0.0;
    double particle_steps_per_s = 0.0; // N * steps / stepping time
    std::uint64_t neighbour_builds = 0;
    double box_side = 0.0;
    double dt = 0.0;
    std::uint64_t sample_interval = 0;
    RelaxationReport preparation;
    std::optional<Estimate> nu; // the measured volume fraction, constant pressure only
    // Correlation coefficient of the errors of the means of Sigma and Pi (engine/
    // BlockingCovariance.hpp); NaN when unknown (a run continued from a checkpoint without it).
    double sigma_pi_correlation = std::numeric_limits<double>::quiet_NaN();

    const Estimate& operator[](Observable o) const { return estimates[o]; }
};

} // namespace jamsweep
