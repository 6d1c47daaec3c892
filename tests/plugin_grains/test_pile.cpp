// Piles poured on the ground: frictionless grains spread flat; frictional
// ones hold a flank angle.
//
// Known limitation (see the report of issue 9): the flank angle is NOT
// atan(μs) within a few degrees. Poured piles of 800-1200 grains measured
// (stacking 0.3, 4 iterations, dt 1/400 s, r 1 cm):
//   μ = 0.3 (atan 16.7°): 21.6° ± 4.3°;  μ = 1.0 (atan 45°): 31.2° ± 4.9°;
// and the angle depends on the solver's stacking (shock propagation)
// strength (stacking 0: ~16° for every μ >= 0.3, the Jacobi iterations let
// the pile creep; stacking 1: 46-55°, interlocking of non-rotating grains).
// So this test asserts only what the model guarantees: no friction, no pile;
// friction, a pile whose angle is clearly above flat and below the
// steepest measured value.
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
