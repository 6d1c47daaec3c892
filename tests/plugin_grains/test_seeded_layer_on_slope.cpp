// A seeded snow layer on a host slope (issue 9): a layer four seeding cells
// thick (about 10 r), seeded and relaxed as the generator does, with the
// "granular" preset and the generator's defaults (damping 1/s, sleep 5 mm/s,
// 4 iterations, 20 substeps at 24 fps). The loose seeded fill (packing
// 0.39) first compacts: a grain that drops straight down by h moves h sin θ
// downhill, which is not sliding; so the layer's creep is measured from
// 0.25 s on (bench_plugin_grains_slope prints both). Measured (plane host):
// at 20° 99.3-100 % of the grains creep less than 2 r over the next 0.75 s
// (mean 0.17-0.19 r, seeds 1-4 and 7); at 50° none do (mean 265 r, seed 7). At 30° such a layer still flows
// (mean 16 r) at the defaults; with stronger shock propagation (stacking
// 2) and 8 iterations it creeps 0.7-2 r (seeds 1-4, 7), but only 48-99 % of
// the grains stay within 2 r by seed: not reliable enough to test.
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

using namespace snowfx::grains;
using grains_test::SlabSdf;

namespace {

struct Creep {
    size_t grains = 0;
    double kept = 0;       // fraction that crept less than 2 r downhill after compaction
    double mean_r = 0;     // mean downhill creep after compaction, in radii
    float overlap = 0;     // worst seed overlap left by the relaxation
};

// stacking and iterations: the solver's shock propagation and iteration
// count (the generator's defaults 0.3 and 4 unless given).
Creep seeded_layer(float deg, float stacking = 0.3f, int iterations = 4) {
    const float r = 0.005f, a = glm::radians(deg), dt = 1.0f / 480;
    const glm::vec3 n(std::sin(a), std::cos(a), 0), u(std::cos(a), -std::sin(a), 0);
    SlabSdf slab(n, u, 4 * kSeedSpacing * r + r, 0.1f);
    SolverSettings s;
    s.damping = 1.0f, s.sleep_velocity = 0.005f;
    s.stacking = stacking, s.iterations = iterations;
    apply(repose_preset("granular"), s);
    GrainSolver solver(s, std::make_shared<PlaneSdf>(n, 0.0f));
    for (auto& g : seed_grains(slab, glm::vec3(-0.2f), glm::vec3(0.2f), r, 7)) solver.add_grain(glm::vec3(g), g.w);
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

