// The cell list with its Verlet skin against the O(N^2) search, during a long sheared run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "TestSystems.hpp"
#include "engine/ContactForces.hpp"

using namespace jamsweep;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// Both parts of the list: the pairs inside the box and those through a face.
PairSet listedPairs(const NeighbourList& list) {
    PairSet out;
    for (std::uint32_t i = 0; i + 1 < list.start().size(); ++i)
        for (std::uint32_t k = list.start()[i]; k < list.start()[i + 1]; ++k)
            EXPECT_TRUE(out.insert({i, list.neighbours()[k]}).second);
    for (const ImagePair& p : list.imagePairs())
        EXPECT_TRUE(out.insert({p.i, p.j}).second);
    EXPECT_EQ(out.size(), list.pairCount()) << "no pair listed twice";
    return out;
}

// Pairs of `list` that overlap now.
PairSet contacts(const NeighbourList& list, const ParticleState& s, const LeesEdwardsBox& box) {
    PairSet out;
    for (const auto& [i, j] : listedPairs(list)) {
        double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j], dvx = 0;
        box.minimumImage(dx, dy, dz, dvx);
        const double rs = s.radius[i] + s.radius[j];
        if (dx * dx + dy * dy + dz * dz < rs * rs) out.insert({i, j});
    }
    return out;
}

// Contact forces by brute force: every pair, nearest image from the box alone (no list, no stored
// image shifts), the linear law written out. The oracle for the list-based pair loop.
std::vector<double> bruteForceForces(const ParticleState& s, const LeesEdwardsBox& box,
                                     double eta) {
    std::vector<double> f(3 * s.size(), 0.0);
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
            double dvx = s.vx[i] - s.vx[j];
            box.minimumImage(dx, dy, dz, dvx);
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double delta = s.radius[i] + s.radius[j] - r;
            if (delta <= 0.0) continue;
            const double vn = (dvx * dx + (s.vy[i] - s.vy[j]) * dy + (s.vz[i] - s.vz[j]) * dz) / r;
            const double fn = delta - eta * vn; // k = 1
            const double c[3] = {fn * dx / r, fn * dy / r, fn * dz / r};
            for (int a = 0; a < 3; ++a)
                f[3 * i + a] += c[a], f[3 * j + a] -= c[a];
        }
    return f;
}

} // namespace

TEST(NeighbourList, CellListAndSkinFindExactlyTheBruteForceContacts) {
    SimulationConfig c;
    c.n = 1728;
    c.nu = 0.66;
    c.shear_rate = 0.05; // fast shear: the offset wraps about every 20 time units
    c.equilibrate_strain = 0.0;
    c.production_strain = 4.0;
    c.seed = 3;
    Simulation sim(c);
    int checks = 0;
    std::size_t contact_total = 0;
    std::uint64_t builds_before = sim.neighbourList().builds();
    while (!sim.finished()) {
        sim.advance(37);
        const ParticleState& s = sim.state();
        NeighbourList brute(0.5, c.skin);
        brute.buildBruteForce(s, sim.box());
        // the list in use, however stale, holds every contact
        const PairSet expected = contacts(brute, s, sim.box());
        EXPECT_EQ(contacts(sim.neighbourList(), s, sim.box()), expected) << "step " << sim.step();
        // and a fresh cell-list build is exactly the brute-force list
        NeighbourList fresh(0.5, c.skin);
        fresh.build(s, sim.box());
        EXPECT_EQ(listedPairs(fresh), listedPairs(brute)) << "step " << sim.step();
        // and the forces through the aged list, image shifts and all, are the brute-force ones
        ParticleState copy = s;
        computeContactForces<LinearSpringDashpot, false>(LinearSpringDashpot({1.0, c.eta}), copy,
                                                         sim.box(), sim.neighbourList(), nullptr);
        const std::vector<double> f = bruteForceForces(s, sim.box(), c.eta);
        double worst = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i)
            worst = std::max({worst, std::abs(copy.fx[i] - f[3 * i]),
                              std::abs(copy.fy[i] - f[3 * i + 1]),
                              std::abs(copy.fz[i] - f[3 * i + 2])});
        EXPECT_LT(worst, 1e-12) << "step " << sim.step();
        contact_total += expected.size();
        ++checks;
    }
    EXPECT_GT(checks, 40);
    EXPECT_GT(sim.neighbourList().imagePairs().size(), 100u)
        << "pairs through the faces are tested too";
    EXPECT_GT(contact_total / checks, 1728u * 2) << "a dense packing has Z > 4";
    EXPECT_GT(sim.neighbourList().builds() - builds_before, 10u) << "the list must be rebuilt";
    EXPECT_GT(sim.box().shearRate() * sim.step() * sim.timeStep(), 3.9) << "several offset wraps";
}

TEST(NeighbourList, SmallBoxFallsBackToBruteForce) {
    auto [s, box] = test::relaxedPacking(32, 0.5, 1);
    NeighbourList a(0.5, 0.3), b(0.5, 0.3);
    a.build(s, box);
    b.buildBruteForce(s, box);
    EXPECT_EQ(listedPairs(a), listedPairs(b));
    EXPECT_GT(a.pairCount(), 0u);
}
