#include "engine/Simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/ContactForces.hpp"

namespace jamsweep {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

[[noreturn]] void blewUp(const std::string& what, std::uint64_t step) {
    throw Error(ErrorCode::RunFailed,
                "the run blew up at step " + std::to_string(step) + ": " + what);
}

} // namespace

Simulation::Simulation(const SimulationConfig& config)
    : m_config(config), m_law(makeContactLaw(config.law, config.eta)) {
    validate(config);
    const auto t0 = std::chrono::steady_clock::now();
    const LeesEdwardsBox still = placeRandomly(m_state, config.n, config.nu, config.seed);
    m_preparation = relaxOverlaps(m_law, m_state, still);
    m_box = LeesEdwardsBox(still.lx(), still.ly(), still.lz(), config.shear_rate);
    m_preparation_s = secondsSince(t0);
    startShear();
    reorder();
    m_list.build(m_state, m_box);
    // Start from the streaming profile: the relaxed packing moves affinely.
    for (std::size_t i = 0; i < m_state.size(); ++i)
        m_state.vx[i] = m_box.streamingVelocity(m_state.z[i]);
    std::visit(
        [&](const auto& law) {
            computeContactForces<std::decay_t<decltype(law)>, false>(law, m_state, m_box, m_list,
                                                                     nullptr);
        },
        m_law);
}

Simulation::Simulation(const SimulationConfig& config, ParticleState state, LeesEdwardsBox box)
    : m_config(config), m_law(makeContactLaw(config.law, config.eta)), m_state(std::move(state)),
      m_box(box) {
    startShear();
    std::visit(
        [&](const auto& law) {
            computeContactForces<std::decay_t<decltype(law)>, false>(law, m_state, m_box, m_list,
                                                                     nullptr);
        },
        m_law);
}

namespace {

// A checkpoint that reads but does not hold a consistent state (a damaged file, a file of another
// build's layout) must be refused here: the pair loop indexes the arrays by the list without
// checks, and out-of-range indices there would be undefined behaviour, not an error.
void validateSnapshot(const SimulationSnapshot& snap) {
    const ParticleState& st = snap.state;
    const std::size_t n = st.size();
    const auto bad = [](const std::string& what) {
        throw Error(ErrorCode::Storage, "the checkpoint is inconsistent: " + what);
    };
    for (const auto* v : {&st.y, &st.z, &st.vx, &st.vy, &st.vz, &st.radius})
        if (v->size() != n) bad("its particle arrays differ in length");
    if (!st.fx.empty() && (st.fx.size() != n || st.fy.size() != n || st.fz.size() != n))
        bad("its force arrays differ in length");
    if (st.id.size() != n) bad("its particle ids are not one per particle");
    std::vector<bool> seen(n, false);
    for (std::uint32_t k : st.id) {
        if (k >= n || seen[k]) bad("its particle ids are not a permutation of 0 .. N-1");
        seen[k] = true;
    }
    const auto& start = snap.list_start;
    if (start.empty() || start.front() != 0 || start.back() != snap.list_neighbours.size())
        bad("its neighbour list's offsets do not span its neighbours");
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
        if (start[i] > start[i + 1]) bad("its neighbour list's offsets decrease");
    for (std::uint32_t j : snap.list_neighbours)
        if (j >= n) bad("a neighbour index is out of range");
    if (snap.list_image_pairs.size() % 3 != 0) bad("its image pairs are not triples");
    for (std::size_t k = 0; k < snap.list_image_pairs.size(); k += 3)
        if (snap.list_image_pairs[k] >= n || snap.list_image_pairs[k + 1] >= n)
            bad("an image pair's index is out of range");
    for (double r : st.radius)
        if (!(r > 0.0 && std::isfinite(r))) bad("a radius is not a positive number");
}

} // namespace

Simulation::Simulation(const SimulationConfig& config, const SimulationSnapshot& snap)
    : m_config(config), m_law(makeContactLaw(config.law, config.eta)), m_state(snap.state),
      m_box(snap.lx, snap.ly, snap.lz, config.shear_rate) {
    validate(config);
    const std::size_t n = m_state.size();
    if (n != config.n || snap.disp_x.size() != n || snap.disp_y.size() != n ||
        snap.disp_z.size() != n || snap.list_start.size() != n + 1)
        throw Error(ErrorCode::Storage, "the checkpoint does not match the task (particle count)");
    validateSnapshot(snap);
    startShear();
    m_box.setOffset(snap.offset);
    m_step = snap.step;
    m_dx = snap.disp_x, m_dy = snap.disp_y, m_dz = snap.disp_z;
    m_since_build = snap.since_build;
    std::vector<ImagePair> image_pairs(snap.list_image_pairs.size() / 3);
    for (std::size_t k = 0; k < image_pairs.size(); ++k) {
        const std::uint32_t code = snap.list_image_pairs[3 * k + 2];
        image_pairs[k] = {snap.list_image_pairs[3 * k], snap.list_image_pairs[3 * k + 1],
                          static_cast<std::int8_t>(static_cast<int>(code & 0xff) - 128),
                          static_cast<std::int8_t>(static_cast<int>((code >> 8) & 0xff) - 128),
                          static_cast<std::int8_t>(static_cast<int>((code >> 16) & 0xff) - 128)};
    }
    m_list.restore(snap.list_start, snap.list_neighbours, std::move(image_pairs),
                   snap.list_offset_at_build, snap.list_builds);
    for (int o = 0; o < kObservableCount; ++o)
        m_stats[o].restore(snap.stats[o]);
    // A checkpoint from before the co-moments were kept leaves them unknown, unless it was taken
    // before production began (nothing to know yet).
    m_sigma_pi_known = snap.sigma_pi_comoment.has_value() ||
                       (snap.stats[kSigma].empty() && snap.stats[kPi].empty());
    if (snap.sigma_pi_comoment) {
        if (snap.sigma_pi_comoment->size() != snap.stats[kSigma].size() ||
            snap.stats[kPi].size() != snap.stats[kSigma].size())
            throw Error(ErrorCode::Storage,
                        "the checkpoint's Sigma-Pi co-moments do not match its blocking levels");
        m_sigma_pi.restore(*snap.sigma_pi_comoment);
    }
    m_preparation = snap.preparation;
    m_preparation_s = snap.preparation_s;
    m_stepping_s = snap.stepping_s;
    if (m_constant_pressure != snap.barostat.has_value())
        throw Error(ErrorCode::Storage, "the checkpoint does not match the task (ensemble)");
    if (snap.barostat) {
        m_barostat_rate = snap.barostat->rate;
        m_lz_at_build = snap.barostat->lz_at_build;
        m_dilation = snap.barostat->dilation;
        m_nu_stats.restore(snap.barostat->nu_stats);
    }
}

SimulationSnapshot Simulation::snapshot() const {
    SimulationSnapshot snap;
    snap.state = m_state;
    snap.lx = m_box.lx(), snap.ly = m_box.ly(), snap.lz = m_box.lz(), snap.offset = m_box.offset();
    snap.step = m_step;
    snap.disp_x = m_dx, snap.disp_y = m_dy, snap.disp_z = m_dz;
    snap.since_build = m_since_build;
    snap.list_start = m_list.start();
    snap.list_neighbours = m_list.neighbours();
    snap.list_builds = m_list.builds();
    snap.list_offset_at_build = m_list.offsetAtBuild();
    for (const ImagePair& p : m_list.imagePairs()) {
        const auto byte = [](std::int8_t v) { return static_cast<std::uint32_t>(v + 128); };
        snap.list_image_pairs.insert(snap.list_image_pairs.end(),
                                     {p.i, p.j, byte(p.nx) | byte(p.ny) << 8 | byte(p.nz) << 16});
    }
    for (int o = 0; o < kObservableCount; ++o)
        snap.stats[o] = m_stats[o].levels();
    if (m_sigma_pi_known) snap.sigma_pi_comoment = m_sigma_pi.comoments();
    snap.preparation = m_preparation;
    snap.preparation_s = m_preparation_s;
    snap.stepping_s = m_stepping_s;
    if (m_constant_pressure)
        snap.barostat =
            BarostatSnapshot{m_barostat_rate, m_lz_at_build, m_dilation, m_nu_stats.levels()};
    return snap;
}

// Puts the particles in cell order, so that a particle's neighbours are close to it in memory;
// large systems would otherwise miss the cache on most pairs. Done at list builds, where the
// displacements restart from zero anyway.
void Simulation::reorder() {
    const std::vector<std::uint32_t> order = m_list.spatialOrder(m_state, m_box);
    if (order.empty()) return;
    auto permute = [&](auto& v) {
        auto copy = v;
        for (std::size_t k = 0; k < order.size(); ++k)
            v[k] = copy[order[k]];
    };
    ParticleState& s = m_state;
    for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.radius, &m_ux,
                    &m_uy, &m_uz})
        permute(*v);
    permute(s.id);
}

void Simulation::startShear() {
    m_dt = effectiveTimeStep(m_config);
    if (m_config.shear_rate > 0.0) {
        m_equil_steps = equilibrationSteps(m_config);
        m_total_steps = m_equil_steps + productionSteps(m_config);
    } else { // unsheared (tests): no strain schedule, the caller decides how far to go
        m_equil_steps = 0;
        m_total_steps = std::numeric_limits<std::uint64_t>::max();
    }
    m_sample_interval = sampleInterval(m_config);
    double max_radius = 0.0;
    for (double r : m_state.radius)
        max_radius = std::max(max_radius, r);
    m_list = NeighbourList(max_radius, m_config.skin);
    m_list.build(m_state, m_box);
    m_dx.assign(m_state.size(), 0.0);
    m_dy.assign(m_state.size(), 0.0);
    m_dz.assign(m_state.size(), 0.0);
    m_ux.assign(m_state.size(), 0.0);
    m_uy.assign(m_state.size(), 0.0);
    m_uz.assign(m_state.size(), 0.0);
    m_since_build = 0.0;
    m_constant_pressure = m_config.ensemble == Ensemble::ConstantPressure;
    if (m_constant_pressure) {
        m_barostat = Barostat(m_config.pi_target, m_config.barostat_strain / m_config.shear_rate);
        // summed in the particles' original order, which a snapshot's memory order is not, so
        // that a continued run has bitwise the same nu
        std::vector<double> cubes(m_state.size());
        for (std::size_t i = 0; i < m_state.size(); ++i) {
            const std::size_t k = i < m_state.id.size() ? m_state.id[i] : i;
            if (k >= cubes.size())
                throw Error(ErrorCode::Storage,
                            "particle id " + std::to_string(k) + " out of range in the state");
            cubes[k] = m_state.radius[i] * m_state.radius[i] * m_state.radius[i];
        }
        m_particle_volume = 0.0;
        for (double c : cubes)
            m_particle_volume += 4.0 / 3.0 * std::numbers::pi * c;
        m_barostat_rate = 0.0;
        m_lz_at_build = m_box.lz();
        m_dilation = 0.0;
    }
}

void Simulation::advance(std::uint64_t max_steps, const SampleSink& sink) {
    const std::uint64_t steps = std::min(max_steps, m_total_steps - m_step);
    if (steps == 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    std::visit(
        [&](const auto& law) {
            using Law = std::decay_t<decltype(law)>;
            if (m_constant_pressure)
                advanceWith<Law, true>(law, steps, sink);
            else
                advanceWith<Law, false>(law, steps, sink);
        },
        m_law);
    m_stepping_s += secondsSince(t0);
}

SimulationResult Simulation::run(const SampleSink& sink) {
    while (!finished())
        advance(m_total_steps, sink);
    return result();
}

// Velocity Verlet. The dashpot needs v(t + dt), which depends on the force being computed. LAMMPS
// uses the half-step velocity v(t + dt/2) there, which over-damps by a factor 1 + eta dt/(2 m_eff)
// (5% at dt = 0.05), an error of first order. We use the prediction
//   v*(t + dt) = v(t + dt/2) + (dt/2) F(t)/m = v(t + dt) + O(dt^2)
// instead, which costs three arrays; docs/timestep.md shows the energy balance it restores.
//
// With kBarostat (constant pressure), each step also scales z and L_z by s = exp(rate dt), with
// the rate that Barostat::rate() gave for P_zz at the end of the previous step, right after the
// drift, so that the forces are evaluated at the scaled positions. Lab-frame x velocities are
// shifted with the streaming profile, so that velocities relative to the flow are kept.
template <class Law, bool kBarostat>
void Simulation::advanceWith(const Law& law, std::uint64_t steps, const SampleSink& sink) {
    ParticleState& s = m_state;
    const std::size_t n = s.size();
    const double dt = m_dt, half_dt = 0.5 * m_dt;
    const double shear = m_box.shearRate();
    double half_lz = 0.5 * m_box.lz();
    const double max_step2 = 0.25 * m_list.skin() * m_list.skin();
    double* x = s.x.data();
    double* y = s.y.data();
    double* z = s.z.data();
    double* vx = s.vx.data();
    double* vy = s.vy.data();
    double* vz = s.vz.data();
    const double* fx = s.fx.data();
    const double* fy = s.fy.data();
    const double* fz = s.fz.data();
    double* px = m_dx.data();
    double* py = m_dy.data();
    double* pz = m_dz.data();
    double* ux = m_ux.data();
    double* uy = m_uy.data();
    double* uz = m_uz.data();
    ContactSums sums;
    // The filtered pair loop pays off once the particle data outgrow the L1 cache (see
    // ContactForces.hpp); the choice is made per run, from N alone.
    PackedPositions* packed = n >= kFilteredPairLoopFrom ? &m_packed : nullptr;

    for (std::uint64_t k = 0; k < steps; ++k) {
        m_box.advance(dt);
        m_since_build += dt;
        // The list holds while every displacement since the build is below this (NaN fails too).
        double scale = 1.0;
        double limit;
        if constexpr (kBarostat) {
            scale = std::exp(m_barostat_rate * dt);
            m_dilation = std::max(m_dilation, std::abs(scale * m_box.lz() / m_lz_at_build - 1.0));
            limit = m_list.displacementLimit(shear, m_since_build, m_dilation);
        } else {
            limit = m_list.displacementLimit(shear, m_since_build);
        }
        const double limit2 = limit > 0.0 ? limit * limit : -1.0;
        // Counts rather than maxima, so that the compiler can vectorise the loop.
        std::int64_t over = 0, jumped = 0;
        for (std::size_t i = 0; i < n; ++i) {
            vx[i] += half_dt * fx[i], vy[i] += half_dt * fy[i], vz[i] += half_dt * fz[i];
            const double ddx = vx[i] * dt, ddy = vy[i] * dt, ddz = vz[i] * dt;
            // displacement relative to the flow, with the streaming velocity at mid-step
            const double jx = ddx - shear * (z[i] + 0.5 * ddz - half_lz) * dt;
            px[i] += jx, py[i] += ddy, pz[i] += ddz;
            jumped += !(jx * jx + ddy * ddy + ddz * ddz <= max_step2);
            over += !(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i] < limit2);
            // not wrapped: positions return to the box at the next list build
            x[i] += ddx, y[i] += ddy, z[i] += ddz;
            ux[i] = vx[i] + half_dt * fx[i], uy[i] = vy[i] + half_dt * fy[i];
            uz[i] = vz[i] + half_dt * fz[i];
        }
        if constexpr (kBarostat) {
            // z -> s z about the bottom face, and L_z with it; u = v - gamma (z - Lz/2) kept
            const double dvx_per_z = (scale - 1.0) * shear;
            for (std::size_t i = 0; i < n; ++i) {
                const double dvx = dvx_per_z * (z[i] - half_lz);
                vx[i] += dvx, ux[i] += dvx;
                z[i] *= scale;
            }
            m_box.setLz(scale * m_box.lz());
            half_lz = 0.5 * m_box.lz();
            if (!(m_box.lz() > 2.0 * m_list.range()))
                blewUp("the barostat shrank the box height to " + std::to_string(m_box.lz()) +
                           " a, below twice the neighbour range",
                       m_step + 1);
        }
        if (jumped > 0) {
            double max_jump2 = 0.0;
            for (std::size_t i = 0; i < n; ++i) {
                const double jz = vz[i] * dt, jy = vy[i] * dt;
                const double jx = vx[i] * dt - shear * (z[i] - 0.5 * jz - half_lz) * dt;
                max_jump2 = std::max(max_jump2, jx * jx + jy * jy + jz * jz);
            }
            // The list is rebuilt before a pair can close by the skin, which fails when one step
            // alone moves a particle half of it: the skin is too small for this rate, or dt
            // too large.
            blewUp("a particle moved " + std::to_string(std::sqrt(max_jump2)) +
                       " a in one step, more than half the skin (" + std::to_string(m_list.skin()) +
                       " a): give a larger skin, or a smaller dt",
                   m_step + 1);
        }
        if (over > 0) {
            for (std::size_t i = 0; i < n; ++i)
                if (!std::isfinite(x[i] + y[i] + z[i] + vx[i] + vy[i] + vz[i]))
                    blewUp("particle " + std::to_string(i) +
                               " has a non-finite position or velocity",
                           m_step + 1);
            for (std::size_t i = 0; i < n; ++i) {
                const double before = vx[i];
                // The skin bounds a move between builds: a box length means a blow-up.
                if (!m_box.wrap(x[i], y[i], z[i], vx[i]))
                    blewUp("particle " + std::to_string(i) +
                               " moved more than a box length since the last list build",
                           m_step + 1);
                ux[i] += vx[i] - before; // the Lees-Edwards velocity jump, if it crossed z
            }
            reorder();
            m_list.build(s, m_box);
            std::fill(m_dx.begin(), m_dx.end(), 0.0);
            std::fill(m_dy.begin(), m_dy.end(), 0.0);
            std::fill(m_dz.begin(), m_dz.end(), 0.0);
            m_since_build = 0.0;
            if constexpr (kBarostat) m_lz_at_build = m_box.lz(), m_dilation = 0.0;
        }
        ++m_step;
        const bool sample = m_step % m_sample_interval == 0;
        // The barostat needs the virial at every step.
        if (sample || kBarostat)
            computeContactForces<Law, true>(law, s, m_box, m_list, &sums, ux, uy, uz, packed);
        else
            computeContactForces<Law, false>(law, s, m_box, m_list, nullptr, ux, uy, uz, packed);
        for (std::size_t i = 0; i < n; ++i)
            vx[i] += half_dt * fx[i], vy[i] += half_dt * fy[i], vz[i] += half_dt * fz[i];
        if constexpr (kBarostat) {
            // instantaneous P_zz = (sum_i m v_z,i^2 + sum_pairs z_ij F_ij,z) / V   [k/a]
            double kzz = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                kzz += vz[i] * vz[i];
            m_barostat_rate = m_barostat.rate((kzz + sums.virial[2]) / m_box.volume(), dt);
        }
        if (sample) {
            Sample smp;
            smp.step = m_step;
            smp.strain = shear * dt * static_cast<double>(m_step);
            smp.values = measureObservables(s, m_box, sums);
            for (double v : smp.values)
                if (!std::isfinite(v)) blewUp("an observable is not finite", m_step);
            if constexpr (kBarostat) smp.nu = m_particle_volume / m_box.volume();
            const Phase phase = m_step > m_equil_steps ? Phase::Production : Phase::Equilibration;
            if (phase == Phase::Production) {
                for (int o = 0; o < kObservableCount; ++o)
                    if ((o != kSigma && o != kPi) || !m_sigma_pi_known)
                        m_stats[o].add(smp.values[o]);
                if (m_sigma_pi_known)
                    m_sigma_pi.add(m_stats[kSigma], m_stats[kPi], smp.values[kSigma],
                                   smp.values[kPi]);
                if constexpr (kBarostat) m_nu_stats.add(*smp.nu);
            }
            if (sink) sink(smp, phase);
        }
    }
}

SimulationResult Simulation::result() const {
    SimulationResult r;
    for (int o = 0; o < kObservableCount; ++o)
        r.estimates[o] = m_stats[o].estimate();
    const std::uint64_t prod = m_step > m_equil_steps ? m_step - m_equil_steps : 0;
    r.strain = m_box.shearRate() * m_dt * static_cast<double>(prod);
    r.steps = m_step;
    r.preparation_s = m_preparation_s;
    r.wall_s = m_preparation_s + m_stepping_s;
    r.particle_steps_per_s =
        m_stepping_s > 0 ? static_cast<double>(m_state.size()) * m_step / m_stepping_s : 0.0;
    r.neighbour_builds = m_list.builds();
    r.box_side = m_box.lz();
    r.dt = m_dt;
    r.sample_interval = m_sample_interval;
    r.preparation = m_preparation;
    if (m_constant_pressure) r.nu = m_nu_stats.estimate();
    if (m_sigma_pi_known)
        r.sigma_pi_correlation = m_sigma_pi.correlation(m_stats[kSigma], m_stats[kPi]);
    return r;
}

} // namespace jamsweep
