#pragma once
// Preparation of the initial state: the paper's four-size mixture placed at random at the target
// volume fraction, then relaxed with FIRE (Bitzek et al., PRL 97, 170201 (2006)) on the elastic
// part of the contact law, so that the first sheared steps start from small overlaps.
#include <cstdint>

#include "engine/ContactLaw.hpp"
#include "engine/LeesEdwardsBox.hpp"
#include "engine/ParticleState.hpp"
#include "engine/RelaxationReport.hpp"

namespace jamsweep {

// Diameters 0.7, 0.8, 0.9 and 1.0 a, N/4 of each (particle i has size i mod 4).
double mixtureDiameter(std::size_t i);
// Solid volume of n particles of the mixture, sum pi d^3 / 6 [a^3].
double mixtureSolidVolume(std::size_t n);
// Side of the cube that holds n particles at volume fraction nu.
double cubeSide(std::size_t n, double nu);

// Random positions, zero velocities. Fills s and returns the box (shear rate 0).
LeesEdwardsBox placeRandomly(ParticleState& s, std::size_t n, double nu, std::uint64_t seed);

// FIRE minimisation of the elastic energy, with the displacement per iteration capped so that the
// large overlaps of a random placement are pushed apart smoothly.
RelaxationReport relaxOverlaps(const ContactLaw& law, ParticleState& s, const LeesEdwardsBox& box,
                               int max_iterations = 4000, double force_tolerance = 1e-6);

} // namespace jamsweep
