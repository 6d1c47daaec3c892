// Same seed -> bit-identical walk; different seeds -> different walks.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>

using namespace snowfx::media;
using namespace snowfx::media::testing;

TEST(WalkDeterminism, SameSeedSameResult) {
    HalfSpaceBoundary half;
    MediumCoefficients m = artist_coefficients({glm::dvec3(0.8, 0.9, 0.97), glm::dvec3(1e-3, 2e-3, 4e-3), 0.85});
    WalkSettings settings;
    int differ = 0;
    for (uint64_t i = 0; i < 200; ++i) {
        Rng a(mix_seed(1, i)), b(mix_seed(1, i)), c(mix_seed(2, i));
        WalkResult ra = random_walk(m, settings, glm::dvec3(0.0), glm::dvec3(0, -1, 0), half, a);
        WalkResult rb = random_walk(m, settings, glm::dvec3(0.0), glm::dvec3(0, -1, 0), half, b);
        WalkResult rc = random_walk(m, settings, glm::dvec3(0.0), glm::dvec3(0, -1, 0), half, c);
        ASSERT_EQ(ra.bounces, rb.bounces);
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(ra.weight[k], rb.weight[k]);
            ASSERT_EQ(ra.point[k], rb.point[k]);
            ASSERT_EQ(ra.direction[k], rb.direction[k]);
        }
        differ += (ra.point != rc.point || ra.bounces != rc.bounces) ? 1 : 0;
    }
    EXPECT_GT(differ, 190);
}
