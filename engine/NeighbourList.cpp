#include "engine/NeighbourList.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/Error.hpp"

namespace jamsweep {

namespace {

struct CellGrid {
    int nx = 0, ny = 0, nz = 0;
    double wx = 0, wy = 0, wz = 0; // cell sides
    bool usable() const { return nx >= 3 && ny >= 3 && nz >= 3; }
    std::size_t cells() const { return static_cast<std::size_t>(nx) * ny * nz; }
    std::uint32_t index(int ix, int iy, int iz) const {
        return static_cast<std::uint32_t>((static_cast<std::size_t>(iz) * ny + iy) * nx + ix);
    }
    // The cell of particle i. Positions may lie outside the box (they are wrapped only at list
    // builds); the cell is that of the wrapped position, which across z shifts x by the offset.
    std::uint32_t cellOf(const ParticleState& s, std::size_t i, const LeesEdwardsBox& box) const {
        double x = s.x[i], y = s.y[i], z = s.z[i], vx = 0.0;
        // More than a box length out: clamped into a wrong cell, its contacts would be missed.
        if (!box.wrap(x, y, z, vx))
            throw Error(ErrorCode::Internal, "neighbour list: particle " + std::to_string(i) +
                                                 " is more than a box length outside the box");
        return index(std::clamp(static_cast<int>(x / wx), 0, nx - 1),
                     std::clamp(static_cast<int>(y / wy), 0, ny - 1),
                     std::clamp(static_cast<int>(z / wz), 0, nz - 1));
    }
};

// Cells at least `range` wide; in a dilute box there would be far more cells than particles (and
// memory to match), so their number is capped at about 2N by making them wider.
CellGrid cellGrid(const LeesEdwardsBox& box, double range, std::size_t n) {
    double nx = std::floor(box.lx() / range), ny = std::floor(box.ly() / range),
           nz = std::floor(box.lz() / range);
    const double cap = std::max(27.0, 2.0 * static_cast<double>(n));
    if (nx * ny * nz > cap) {
        const double shrink = std::cbrt(nx * ny * nz / cap);
        nx = std::max(3.0, std::floor(nx / shrink));
        ny = std::max(3.0, std::floor(ny / shrink));
        nz = std::max(3.0, std::floor(nz / shrink));
    }
    CellGrid g{static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz), 0, 0, 0};
    g.wx = box.lx() / g.nx, g.wy = box.ly() / g.ny, g.wz = box.lz() / g.nz;
    return g;
}

} // namespace

// Each pair is listed within its own contact distance plus the skin: in the four-size mixture
// that lists about half as many pairs as one range for all.
double NeighbourList::pairRange2(const ParticleState& s, std::size_t i, std::size_t j) const {
    const double r = s.radius[i] + s.radius[j] + m_skin;
    return r * r;
}

void NeighbourList::consider(const ParticleState& s, const LeesEdwardsBox& box, std::uint32_t i,
                             std::uint32_t j) {
    // Nearest image, counting the periodic shifts as it goes. Positions lie within half a skin of
    // the box, so one shift along z and y is enough; x may need two after the offset.
    const double lx = box.lx(), ly = box.ly(), lz = box.lz();
    double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
    int nx = 0, ny = 0, nz = 0;
    if (dz > 0.5 * lz) {
        dz -= lz, dx -= box.offset(), nz = 1;
    } else if (dz < -0.5 * lz) {
        dz += lz, dx += box.offset(), nz = -1;
    }
    while (dx > 0.5 * lx)
        dx -= lx, ++nx;
    while (dx < -0.5 * lx)
        dx += lx, --nx;
    if (dy > 0.5 * ly) {
        dy -= ly, ny = 1;
    } else if (dy < -0.5 * ly) {
        dy += ly, ny = -1;
    }
    if (dx * dx + dy * dy + dz * dz >= pairRange2(s, i, j)) return;
    if (nx == 0 && ny == 0 && nz == 0)
        m_neighbours.push_back(j);
    else
        m_image_pairs.push_back({i, j, static_cast<std::int8_t>(nx), static_cast<std::int8_t>(ny),
                                 static_cast<std::int8_t>(nz)});
}

std::vector<std::uint32_t> NeighbourList::spatialOrder(const ParticleState& s,
                                                       const LeesEdwardsBox& box) const {
    const CellGrid grid = cellGrid(box, m_range, s.size());
    if (!grid.usable()) return {};
    const std::size_t n = s.size();
    const std::size_t ncells = grid.cells();
    std::vector<std::uint32_t> cell(n), count(ncells + 1, 0), order(n);
    for (std::size_t i = 0; i < n; ++i) {
        cell[i] = grid.cellOf(s, i, box);
        ++count[cell[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c)
        count[c + 1] += count[c];
    for (std::size_t i = 0; i < n; ++i)
        order[count[cell[i]]++] = static_cast<std::uint32_t>(i);
    return order;
}

void NeighbourList::buildBruteForce(const ParticleState& s, const LeesEdwardsBox& box) {
    const std::size_t n = s.size();
    m_start.assign(n + 1, 0);
    m_neighbours.clear();
    m_image_pairs.clear();
    m_offset_at_build = box.offset();
    for (std::size_t i = 0; i < n; ++i) {
        m_start[i] = static_cast<std::uint32_t>(m_neighbours.size());
        for (std::size_t j = i + 1; j < n; ++j)
            consider(s, box, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
    m_start[n] = static_cast<std::uint32_t>(m_neighbours.size());
    ++m_builds;
}

void NeighbourList::build(const ParticleState& s, const LeesEdwardsBox& box) {
    const CellGrid grid = cellGrid(box, m_range, s.size());
    if (!grid.usable()) {
        buildBruteForce(s, box);
        return;
    }
    const int ncx = grid.nx, ncy = grid.ny, ncz = grid.nz;
    const std::size_t n = s.size();
    const double wx = grid.wx;
    const std::size_t ncells = grid.cells();
    auto cellIndex = [&](int ix, int iy, int iz) { return grid.index(ix, iy, iz); };
    auto wrapIndex = [](int i, int nc) { return ((i % nc) + nc) % nc; };

    // Counting sort of particles into cells; within a cell particles keep index order.
    m_cell_of.resize(n);
    m_cell_start.assign(ncells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        m_cell_of[i] = grid.cellOf(s, i, box);
        ++m_cell_start[m_cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c)
        m_cell_start[c + 1] += m_cell_start[c];
    m_cell_particles.resize(n);
    {
        std::vector<std::uint32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            m_cell_particles[fill[m_cell_of[i]]++] = static_cast<std::uint32_t>(i);
    }

    // Stencil of each cell. Across a z face the image row is displaced by -+offset along x, so
    // four x cells cover the reach there instead of three.
    m_stencil_start.assign(ncells + 1, 0);
    m_stencil.clear();
    const double shift_cells = box.offset() / wx;
    std::vector<std::uint32_t> cells;
    for (int iz = 0; iz < ncz; ++iz)
        for (int iy = 0; iy < ncy; ++iy)
            for (int ix = 0; ix < ncx; ++ix) {
                cells.clear();
                for (int dz = -1; dz <= 1; ++dz) {
                    int izn = iz + dz, image = 0;
                    if (izn < 0) izn += ncz, image = -1;
                    if (izn >= ncz) izn -= ncz, image = 1;
                    int lo = ix - 1, hi = ix + 1;
                    if (image != 0) {
                        lo = static_cast<int>(std::floor(ix - 1 - image * shift_cells));
                        hi = lo + 3;
                    }
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int jx = lo; jx <= hi; ++jx)
                            cells.push_back(
                                cellIndex(wrapIndex(jx, ncx), wrapIndex(iy + dy, ncy), izn));
                }
                std::sort(cells.begin(), cells.end());
                cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
                m_stencil.insert(m_stencil.end(), cells.begin(), cells.end());
                m_stencil_start[cellIndex(ix, iy, iz) + 1] =
                    static_cast<std::uint32_t>(cells.size());
            }
    for (std::size_t c = 0; c < ncells; ++c)
        m_stencil_start[c + 1] += m_stencil_start[c];

    m_start.assign(n + 1, 0);
    m_neighbours.clear();
    m_image_pairs.clear();
    m_offset_at_build = box.offset();
    for (std::size_t i = 0; i < n; ++i) {
        m_start[i] = static_cast<std::uint32_t>(m_neighbours.size());
        const std::uint32_t c = m_cell_of[i];
        for (std::uint32_t k = m_stencil_start[c]; k < m_stencil_start[c + 1]; ++k) {
            const std::uint32_t cn = m_stencil[k];
            for (std::uint32_t p = m_cell_start[cn]; p < m_cell_start[cn + 1]; ++p) {
                const std::uint32_t j = m_cell_particles[p];
                if (j > i) consider(s, box, static_cast<std::uint32_t>(i), j);
            }
        }
    }
    m_start[n] = static_cast<std::uint32_t>(m_neighbours.size());
    ++m_builds;
}

} // namespace jamsweep
