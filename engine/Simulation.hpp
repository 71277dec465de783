#pragma once
// One sheared run, at constant volume or constant pressure: preparation, equilibration and
// production with steady-state statistics. The contact law and the ensemble are chosen once per
// advance() call; the step loop is instantiated per law and per ensemble, so no per-pair dispatch
// happens and the constant-volume loop carries no barostat code.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "engine/Barostat.hpp"
#include "engine/BlockingCovariance.hpp"
#include "engine/ContactLaw.hpp"
#include "engine/LeesEdwardsBox.hpp"
#include "engine/NeighbourList.hpp"
#include "engine/Observables.hpp"
#include "engine/Packing.hpp"
#include "engine/ParticleState.hpp"
#include "engine/SimulationConfig.hpp"
#include "engine/SimulationResult.hpp"
#include "engine/SimulationSnapshot.hpp"
#include "engine/SteadyStateStats.hpp"

namespace jamsweep {

enum class Phase { Equilibration, Production };

// From this many particles on, the pair loop runs its single-precision filter first
// (bench/engine_bench: slower at N = 1728, faster at 6912 and above).
inline constexpr std::size_t kFilteredPairLoopFrom = 4096;

// Called on every sample, in both phases (statistics use production samples only).
using SampleSink = std::function<void(const Sample&, Phase)>;

class Simulation {
public:
    // Validates the configuration, places and relaxes the packing, and starts the shear.
    explicit Simulation(const SimulationConfig& config);
    // Starts from a given state instead (tests): no preparation and no validation.
    Simulation(const SimulationConfig& config, ParticleState state, LeesEdwardsBox box);
    // Continues a run from its snapshot; the continuation is bitwise that of the original.
    Simulation(const SimulationConfig& config, const SimulationSnapshot& snapshot);

    SimulationSnapshot snapshot() const;

    // Runs up to max_steps further steps, stopping at the end of production.
    void advance(std::uint64_t max_steps, const SampleSink& sink = {});
    // Runs to the end and returns the result.
    SimulationResult run(const SampleSink& sink = {});
    bool finished() const noexcept { return m_step >= m_total_steps; }
    SimulationResult result() const;

    const SimulationConfig& config() const noexcept { return m_config; }
    const ParticleState& state() const noexcept { return m_state; }
    const LeesEdwardsBox& box() const noexcept { return m_box; }
    const ContactLaw& law() const noexcept { return m_law; }
    const NeighbourList& neighbourList() const noexcept { return m_list; }
    std::uint64_t step() const noexcept { return m_step; }
    std::uint64_t totalSteps() const noexcept { return m_total_steps; }
    std::uint64_t equilibrationStepCount() const noexcept { return m_equil_steps; }
    double timeStep() const noexcept { return m_dt; }

private:
    void startShear();
    void reorder();
    template <class Law, bool kBarostat>
    void advanceWith(const Law& law, std::uint64_t steps, const SampleSink& sink);

    SimulationConfig m_config;
    ContactLaw m_law;
    ParticleState m_state;
    LeesEdwardsBox m_box;
    NeighbourList m_list;
    double m_dt = 0.0;
    std::uint64_t m_equil_steps = 0, m_total_steps = 0, m_sample_interval = 1;
    std::uint64_t m_step = 0;
    // displacement relative to the streaming flow since the last list build
    std::vector<double> m_dx, m_dy, m_dz;
    double m_since_build = 0.0;
    // predicted full-step velocities for the dashpot
    std::vector<double> m_ux, m_uy, m_uz;
    PackedPositions m_packed; // work space of the filtered pair loop
    std::array<BlockingAccumulator, kObservableCount> m_stats;
    BlockingCovariance m_sigma_pi; // Sigma and Pi are added to m_stats through it
    bool m_sigma_pi_known = true;  // false after a checkpoint that did not carry it
    RelaxationReport m_preparation;
    double m_preparation_s = 0.0, m_stepping_s = 0.0;
    // constant pressure
    bool m_constant_pressure = false;
    Barostat m_barostat;
    double m_particle_volume = 0.0; // sum of the spheres' volumes, for nu
    double m_barostat_rate = 0.0;   // d ln L_z / dt for the next step
    double m_lz_at_build = 0.0, m_dilation = 0.0;
    BlockingAccumulator m_nu_stats;
};

} // namespace jamsweep
