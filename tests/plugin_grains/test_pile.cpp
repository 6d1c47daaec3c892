// Piles poured on the ground: frictionless grains spread flat; frictional
// ones hold a flank angle.
//
// Known gap (issue 9): the pile angle does NOT follow the friction
// coefficient. The Coulomb part of the model is exact (a single grain starts
// sliding at atan(μs): test_pbd_solver's SlidingStartsAtTheCoulombAngle), but
// a pile's angle is set by the interlocking of non-rotating grains (PBD
// spheres do not roll, i.e. infinite rolling resistance), not by atan(μ).
// Survey, 1000 grains poured (stacking 0.3, 4 iterations, dt 1/400 s, r 1 cm,
// damping 1/s), angle per seed 1/2/3 (± sector standard error):
//   μ = 0.3 (atan 16.7°): 32.5 ± 2.8, 30.3 ± 1.8, 34.4 ± 2.3  → 32.4 ± 2.0 (sd over seeds)
//   μ = 0.6 (atan 31.0°): 33.2 ± 4.6, 33.0 ± 1.9, 29.9 ± 4.8  → 32.0 ± 1.9
//   μ = 1.0 (atan 45.0°): 60.5 ± 4.6, 46.5 ± 5.0, 30.1 ± 13.5 → 45.7 ± 15 (lock-up, erratic)
// (600-grain piles: seed-to-seed sd ≈ 10°, too small to measure anything.)
// The angle is flat in μ over 0.3-0.6 and erratic above: no monotone relation can be asserted,
// and it also depends on the solver's stacking strength (stacking 0: ~16°,
// stacking 1: 46-55°). So this test asserts only what the model guarantees:
// no friction, no pile (< 3°); friction, a pile clearly above flat (> 10°
// at 3 sector standard errors) and below 65°.
#include "grain_scenes.h"
#include "splat_png.h"

#include <gtest/gtest.h>

using namespace snowfx::grains;

namespace {

grains_test::PileAngle poured(float mu, const char* png) {
    SolverSettings s;
    s.static_friction = s.kinetic_friction = mu;
    s.damping = 1.0f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    const float r = 0.01f;
    grains_test::pour_pile(solver, 1000, r, 1.0f / 400, 0.5f);
    grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/" + png, solver.positions(), solver.radii(), 2);
    EXPECT_LT(grains_test::worst_overlap_fraction(solver.positions(), solver.radii()), 0.05) << "mu " << mu;
    return grains_test::pile_angle(solver.positions(), r);
}

}  // namespace

TEST(GrainPile, FrictionlessGrainsSpreadFlat) {
    auto a = poured(0.0f, "pile_frictionless.png");
    EXPECT_LT(a.peak, 2.5 * 0.02) << "more than two layers high";
    EXPECT_LT(a.mean_deg, 3.0);
}

TEST(GrainPile, FrictionalGrainsHoldAFlankAngle) {
    auto a = poured(0.6f, "pile_mu06.png");
    std::printf("pile angle (mu 0.6): %.1f +- %.1f deg over %d sectors\n", a.mean_deg, a.stderr_deg, a.sectors);
    EXPECT_GT(a.mean_deg - 3 * a.stderr_deg, 10.0);
    EXPECT_LT(a.mean_deg + 3 * a.stderr_deg, 65.0);
}

