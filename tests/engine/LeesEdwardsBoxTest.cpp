// Lees-Edwards boundary conditions: images across z are displaced and move with the flow.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSystems.hpp"
#include "engine/ContactForces.hpp"

using namespace jamsweep;

namespace {

// Force on particle 0 of a two-particle system.
std::array<double, 3> pairForce(const ParticleState& s, const LeesEdwardsBox& box) {
    ParticleState copy = s;
    NeighbourList list(0.5, 0.3);
    list.buildBruteForce(copy, box);
    LinearSpringDashpot law({1.0, 0.7});
    computeContactForces<LinearSpringDashpot, false>(law, copy, box, list, nullptr);
    return {copy.fx[0], copy.fy[0], copy.fz[0]};
}

double wrapX(double x, double l) {
    return x - l * std::floor(x / l);
}

} // namespace

TEST(LeesEdwardsBox, PairAcrossTheZFaceFeelsTheBulkForce) {
    const double side = 8.0, gamma = 0.37;
    LeesEdwardsBox box(side, side, side, gamma);
    const double rel_x = 0.31, rel_y = -0.22, rel_z = 0.57; // r_i - r_j through the face
    int wraps_seen = 0;
    double last_offset = 0.0;
    for (int k = 0; k < 60; ++k) {
        box.advance(0.93); // the offset walks through several wraps of Lx
        if (box.offset() < last_offset) ++wraps_seen;
        last_offset = box.offset();

        // i just above the bottom face, j just below the top face: j's image below is at
        // (x_j - offset, y_j, z_j - L) and moves with v_j - gamma L.
        ParticleState across;
        across.resize(2);
        across.radius = {0.5, 0.45};
        across.x[0] = 3.1, across.y[0] = 0.1, across.z[0] = 0.2;
        across.x[1] = wrapX(across.x[0] - rel_x + box.offset(), side);
        across.y[1] = across.y[0] - rel_y + side;
        across.z[1] = across.z[0] - rel_z + side;
        across.vx = {0.011 + box.streamingVelocity(across.z[0]),
                     0.013 + box.streamingVelocity(across.z[1])};
        across.vy = {-0.02, 0.005};
        across.vz = {0.004, -0.03};

        // The same pair in the bulk, with j's velocity seen as its image's.
        ParticleState bulk = across;
        bulk.z[0] = 4.0;
        bulk.x[1] = wrapX(across.x[0] - rel_x, side);
        bulk.y[1] = across.y[0] - rel_y;
        bulk.z[1] = bulk.z[0] - rel_z;
        bulk.vx[0] = across.vx[0];
        bulk.vx[1] = across.vx[1] - gamma * side;

        const auto fa = pairForce(across, box);
        const auto fb = pairForce(bulk, box);
        ASSERT_GT(std::abs(fb[0]) + std::abs(fb[2]), 1e-3) << "the pair must be in contact";
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(fa[a], fb[a], 1e-12) << "step " << k << " axis " << a;
    }
    EXPECT_GE(wraps_seen, 3);
}

TEST(LeesEdwardsBox, CrossingTheTopFaceShiftsPositionAndVelocity) {
    const double side = 10.0, gamma = 0.2;
    LeesEdwardsBox box(side, side, side, gamma);
    box.advance(3.3); // offset = 0.2 * 10 * 3.3 = 6.6
    EXPECT_NEAR(box.offset(), 6.6, 1e-12);
    double x = 5.0, y = 1.0, z = side + 0.01, vx = 1.0;
    const double peculiar_before = vx - box.streamingVelocity(z);
    ASSERT_TRUE(box.wrap(x, y, z, vx));
    EXPECT_NEAR(z, 0.01, 1e-12);
    EXPECT_NEAR(x, wrapX(5.0 - 6.6, side), 1e-12);
    EXPECT_NEAR(vx, 1.0 - gamma * side, 1e-12); // leaving the top, it enters the slower bottom
    // The velocity relative to the flow is continuous across the face.
    EXPECT_NEAR(vx - box.streamingVelocity(z), peculiar_before, 1e-12);

    double x2 = 5.0, y2 = 1.0, z2 = -0.01, vx2 = 0.0;
    ASSERT_TRUE(box.wrap(x2, y2, z2, vx2));
    EXPECT_NEAR(vx2, gamma * side, 1e-12);
    EXPECT_NEAR(x2, wrapX(5.0 + 6.6, side), 1e-12);
    double x3 = 5.0, y3 = 1.0, z3 = 2.5 * side, vx3 = 0.0;
    EXPECT_FALSE(box.wrap(x3, y3, z3, vx3)) << "a jump of more than a box is an escape";
}

TEST(LeesEdwardsBox, MinimumImageAcrossTheFace) {
    const double side = 10.0, gamma = 0.1;
    LeesEdwardsBox box(side, side, side, gamma);
    box.advance(2.0); // offset 2
    double dx = 0.5 - 2.7, dy = 0.0, dz = 0.3 - 9.8, dvx = 0.0;
    box.minimumImage(dx, dy, dz, dvx);
    // j at (2.7, ., 9.8) has its image below at (0.7, ., -0.2)
    EXPECT_NEAR(dz, 0.5, 1e-12);
    EXPECT_NEAR(dx, -0.2, 1e-12);
    EXPECT_NEAR(dvx, gamma * side, 1e-12);
}
