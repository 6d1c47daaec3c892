// A seeded snow layer on a host slope (issue 9): a layer four seeding cells
// thick (about 10 r), seeded and relaxed as the generator does, with the
// "granular" preset and the generator's defaults (damping 1/s, sleep 5 mm/s,
// 8 Gauss–Seidel iterations, stacking 0.3, 20 substeps at 24 fps). The loose
// seeded fill (packing 0.39) first compacts: a grain that drops straight
// down by h moves h sin θ downhill, which is not sliding; so the layer's
// creep is measured from 0.25 s on (survey_plugin_grains_slope prints both).
// Measured (plane host, seed 7): at 20° 100 % of the grains creep less than
// 2 r over the next 0.75 s; at 30° 96-98 % (seeds 1-6 below); at 50° none
// (mean 251 r).
// Before (Jacobi with averaging, 4 iterations) the 30° layer flowed: 0 %
// kept, mean 16 r.
#include "grain_scenes.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"
#include "grains/repose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

using namespace snowfx::plugin::grains;
using grains_test::SlabSdf;

namespace {

struct Creep {
    size_t grains = 0;
    double kept = 0;       // fraction that crept less than 2 r downhill after compaction
    double mean_r = 0;     // mean downhill creep after compaction, in radii
    float overlap = 0;     // worst seed overlap left by the relaxation
};

// limit_deg > 0: the slope limit (pbd_slope_limit.cpp) at that angle, its
// failing layer with kinetic friction `slide`.
Creep seeded_layer(float deg, uint64_t seed = 7, float limit_deg = 0, float slide = 0) {
    const float r = 0.005f, a = glm::radians(deg), dt = 1.0f / 480;
    const glm::vec3 n(std::sin(a), std::cos(a), 0), u(std::cos(a), -std::sin(a), 0);
    SlabSdf slab(n, u, 4 * kSeedSpacing * r + r, 0.1f);
    SolverSettings s;
    s.damping = 1.0f, s.sleep_velocity = 0.005f;
    apply(repose_preset("granular"), s);
    s.max_slope = glm::radians(limit_deg);
    s.slide_friction = slide;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(n, 0.0f));
    for (auto& g : seed_grains(slab, glm::vec3(-0.2f), glm::vec3(0.2f), r, seed)) solver.add_grain(glm::vec3(g), g.w);
    Creep c;
    c.overlap = solver.relax_overlaps(64, 8);
    for (int k = 0; k < int(0.25f / dt); ++k) solver.substep(dt);
    const std::vector<glm::vec3> compacted = solver.positions();
    for (int k = 0; k < int(0.75f / dt); ++k) solver.substep(dt);
    c.grains = solver.size();
    size_t kept = 0;
    for (size_t i = 0; i < c.grains; ++i) {
        const float moved = glm::dot(solver.positions()[i] - compacted[i], u);
        kept += moved < 2 * r;
        c.mean_r += moved / r;
    }
    c.kept = double(kept) / double(c.grains);
    c.mean_r /= double(c.grains);
    return c;
}

}  // namespace

TEST(SeededLayer, RelaxedSeedsOverlapLessThanOnePercent) {
    const Creep c = seeded_layer(20);
    ASSERT_GT(c.grains, 500u);
    EXPECT_LT(c.overlap, 0.01f) << "relax_overlaps stops at a worst overlap of 1 % of the contact distance";
}

TEST(SeededLayer, HoldsAtTwentyDegreesAndSlidesAtFifty) {
    const Creep flat = seeded_layer(20), steep = seeded_layer(50);
    std::printf("20 deg: %zu grains, %.1f %% kept, mean creep %.2f r; 50 deg: %zu grains, %.1f %% kept, mean %.1f r\n",
                flat.grains, 100 * flat.kept, flat.mean_r, steep.grains, 100 * steep.kept, steep.mean_r);
    // tan 20° = 0.36 < μ 0.6-0.7: the compacted layer stays.
    EXPECT_GE(flat.kept, 0.9);
    // tan 50° = 1.19 > μs 0.7: it slides at the kinetic rate, g (sin θ - μk cos θ) t² / 2 ≈ 1 m in
    // 0.75 s from rest, far more than 2 r.
    EXPECT_LE(steep.kept, 0.1);
    EXPECT_GT(steep.mean_r, 20.0);
}


// tan 30° = 0.58 < μs 0.7: the layer must hold in bulk, not only its
// bottom row (the Jacobi solver's averaged friction let it flow, mean creep
// 16 r). Measured at the defaults (granular preset, cohesion 0.02), seeds
// 1-6: 95.7-97.7 % kept (mean 96.5, SD 0.8 %), mean creep 0.32-0.55 r (mean
// 0.42, SD 0.08 r). Limits: kept >= 90 % (the target; the worst seed
// is 7 SD above it) and mean creep < 2 r (the "kept" distance; 20 SD above
// the mean: a layer that starts to flow creeps tens of radii).
TEST(SeededLayer, HoldsAtThirtyDegrees) {
    for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
        const Creep c = seeded_layer(30, seed);
        std::printf("30 deg seed %d: %zu grains, %.1f %% kept, mean creep %.2f r\n", int(seed), c.grains,
                    100 * c.kept, c.mean_r);
        EXPECT_GE(c.kept, 0.9) << "seed " << seed;
        EXPECT_LT(c.mean_r, 2.0) << "seed " << seed;
    }
}

// The slope limit at the preset's angle (42°) reads the surface of a 30°
// layer as steeper for a few grains (its estimate is noisy). With a
// frictionless failing layer those grains slid and the layer crept (62-75 %
// kept, seeds 1-6); with the failing layer sliding at μk (0.6 > tan 30°)
// it holds as without the limit (93-98 % measured, seeds 1-6).
TEST(SeededLayer, HoldsAtThirtyDegreesUnderTheSlopeLimitWithSlidingFriction) {
    const float mu_k = repose_preset("granular").kinetic_friction;
    for (uint64_t seed : {1, 2, 3}) {
        const Creep c = seeded_layer(30, seed, 42, mu_k);
        std::printf("30 deg, limit 42 deg, slide mu %.2f, seed %d: %zu grains, %.1f %% kept, mean creep %.2f r\n",
                    mu_k, int(seed), c.grains, 100 * c.kept, c.mean_r);
        EXPECT_GE(c.kept, 0.9) << "seed " << seed;
        EXPECT_LT(c.mean_r, 2.0) << "seed " << seed;
    }
}
