#pragma once
// Verlet neighbour list built from a cell list that knows the Lees-Edwards image offset.
// Every pair closer than r_i + r_j + skin at build time is stored once (i < j). The cells are at
// least range() = 2 r_max + skin wide.
#include <cstdint>
#include <vector>

#include "engine/LeesEdwardsBox.hpp"
#include "engine/ParticleState.hpp"

namespace jamsweep {

class NeighbourList {
public:
    NeighbourList() = default;
    NeighbourList(double max_radius, double skin) : m_skin(skin), m_range(2.0 * max_radius + skin) {}

    double skin() const noexcept { return m_skin; }
    double range() const noexcept { return m_range; }

    // Cell-list build, O(N). Falls back to the O(N^2) search when the box holds fewer than three
    // cells along some axis.
    void build(const ParticleState& s, const LeesEdwardsBox& box);
    // The O(N^2) reference search: the oracle for the cell-list build.
    void buildBruteForce(const ParticleState& s, const LeesEdwardsBox& box);

    // The list stays complete while no pair can have closed by more than the skin. A pair's
    // separation changes by at most |D_i| + |D_j| + |gamma| * listRange * t, where D is the
    // displacement relative to the streaming flow and t the time since the build.
    bool isValid(double max_peculiar_displacement, double shear_rate, double elapsed) const noexcept {
        const double affine = (shear_rate < 0 ? -shear_rate : shear_rate) * m_range * elapsed;
        return 2.0 * max_peculiar_displacement + affine < m_skin;
    }

    const std::vector<std::uint32_t>& start() const noexcept { return m_start; }
    const std::vector<std::uint32_t>& neighbours() const noexcept { return m_neighbours; }
    std::size_t pairCount() const noexcept { return m_neighbours.size(); }
    std::uint64_t builds() const noexcept { return m_builds; }

    // Restores a saved list exactly (checkpoints), so that the pair order is the same.
    void restore(std::vector<std::uint32_t> start, std::vector<std::uint32_t> neighbours,
                 std::uint64_t builds) {
        m_start = std::move(start);
        m_neighbours = std::move(neighbours);
        m_builds = builds;
    }

private:
    double pairRange2(const ParticleState& s, std::size_t i, std::size_t j) const;

    double m_skin = 0.3;
    double m_range = 1.3;
    std::vector<std::uint32_t> m_start;      // CSR offsets, size N + 1
    std::vector<std::uint32_t> m_neighbours; // j > i for each i
    std::uint64_t m_builds = 0;

    // cell-list work arrays, kept to avoid reallocation
    std::vector<std::uint32_t> m_cell_of, m_cell_start, m_cell_particles;
    std::vector<std::uint32_t> m_stencil_start, m_stencil;
};

} // namespace jamsweep
