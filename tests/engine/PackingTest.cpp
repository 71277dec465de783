// The preparation's report against a brute-force pass over every pair: its largest overlap must
// count the pairs that touch through a face of the box as well as those inside it (it missed
// them until 2026-12-17, and with them the largest overlap of most small packings).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/ContactLaw.hpp"
#include "engine/Packing.hpp"

using namespace jamsweep;

namespace {

double bruteForceMaxOverlap(const ParticleState& s, const LeesEdwardsBox& box) {
    double largest = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j], dvx = 0.0;
            box.minimumImage(dx, dy, dz, dvx);
            largest = std::max(largest,
                               s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
        }
    return largest;
}

} // namespace

TEST(Packing, TheLargestOverlapReportedIsTheLargestOfEveryPair) {
    // Jammed (nu 0.68 is above nu_c): overlaps remain after the relaxation. Small boxes, where
    // most pairs near the largest overlap reach through a face.
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        ParticleState s;
        const LeesEdwardsBox box = placeRandomly(s, 256, 0.68, seed);
        const RelaxationReport r =
            relaxOverlaps(makeContactLaw(ContactLawKind::Linear, 0.0), s, box);
        const double expected = bruteForceMaxOverlap(s, box);
        ASSERT_GT(expected, 0.0) << "seed " << seed;
        EXPECT_NEAR(r.max_overlap, expected, 1e-12 * expected) << "seed " << seed;
    }
}
