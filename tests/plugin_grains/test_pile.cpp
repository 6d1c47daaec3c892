// Piles poured on the ground (snow-physics.md check 6: deposit on a point
// until steady): the flank angle follows the friction coefficient.
//
// Prediction: a pile poured from above fails by its surface layer sliding
// over the grains beneath, so its flank cannot stand flatter than the
// Coulomb angle of the grain-grain contact, tan θ = μ (the "sliding-limited"
// repose of Nedderman, Statics and kinematics of granular materials, 1992;
// the PBD friction here is exact Coulomb per contact, see pbd_solver.h).
// It may stand steeper: the grains do not rotate, so a grain resting in the
// pocket of three others must climb out to move (rolling is only modelled
// for a grain on a single contact, resisted by μr), and such interlocking
// raises piles of non-rotating spheres above atan μ (Zhou et al. 1999,
// Physica A 269, "Rolling friction in the dynamic simulation of sandpile
// formation": the angle rises with the rolling resistance).
//
// Measured with the Gauss–Seidel solver (8 iterations, stacking 0.3; this
// test's seeds 1-4): 17.0±0.6, 30.4±1.2, 36.8±1.3 deg at μ 0.1, 0.2, 0.3
// (atan μ 5.7, 11.3, 16.7): 11-20 deg above Coulomb. The Jacobi solver's
// piles stood at 9.5±1.2, 16.2±1.0, 23.3±1.7, closer to atan μ only because
// its averaging divided a grain's friction by its contact count (which also
// let thick layers flow down slopes they should hold,
// test_seeded_layer_on_slope.cpp). So this test checks what the physics
// guarantees: no pile flatter than atan μ (lower bound, Student's t 99 %
// times the standard error over seeds), growth with μ, and μ = 0 spreading
// flat. The offset above atan μ is open (issue #9).
//
// Angle measurement (grain_scenes.h pile_angle): per azimuthal sector, a
// least-squares line through the pile's top surface profile between 20 % and
// 80 % of the peak height; the pile's angle is the mean over 8 sectors.
#include "grain_scenes.h"
#include "splat_png.h"

#include <gtest/gtest.h>

using namespace snowfx::grains;

namespace {

constexpr float kR = 0.01f;
constexpr int kGrains = 1000;

struct PileRun {
    double angle_deg;
    double overlap;
};

PileRun poured(float mu, uint64_t seed, const std::string& png = "") {
    SolverSettings s;
    s.static_friction = s.kinetic_friction = mu;
    s.damping = 1.0f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    grains_test::pour_pile(solver, kGrains, kR, 1.0f / 400, 0.5f, seed);
    if (!png.empty())
        grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/" + png, solver.positions(), solver.radii(), 2);
    return {grains_test::pile_angle(solver.positions(), kR).mean_deg,
            grains_test::worst_overlap_fraction(solver.positions(), solver.radii())};
}

}  // namespace

TEST(GrainPile, FrictionlessGrainsSpreadFlat) {
    SolverSettings s;
    s.static_friction = s.kinetic_friction = 0;
    s.damping = 1.0f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    grains_test::pour_pile(solver, kGrains, kR, 1.0f / 400, 0.5f, 1);
    grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/pile_frictionless.png", solver.positions(),
                              solver.radii(), 2);
    auto a = grains_test::pile_angle(solver.positions(), kR);
    EXPECT_LT(a.peak, 2.5 * 2 * kR) << "more than two layers high";
    EXPECT_LT(a.mean_deg, 3.0);
}

TEST(GrainPile, AngleGrowsWithFrictionAndIsNoFlatterThanCoulomb) {
    // Student's t, 99 % two-sided, 3 degrees of freedom (4 seeds).
    constexpr int kSeeds = 4;
    constexpr double kT = 5.841;
    double previous = 0;
    for (float mu : {0.1f, 0.2f, 0.3f}) {
        std::vector<double> a;
        for (int k = 0; k < kSeeds; ++k) {
            auto run = poured(mu, uint64_t(k + 1), k == 0 ? "pile_mu" + std::to_string(int(mu * 10)) + ".png" : "");
            EXPECT_LT(run.overlap, 0.05) << "mu " << mu << " seed " << k + 1;
            a.push_back(run.angle_deg);
        }
        double m = 0, v = 0;
        for (double x : a) m += x;
        m /= kSeeds;
        for (double x : a) v += (x - m) * (x - m);
        const double se = std::sqrt(v / (kSeeds - 1) / kSeeds);
        const double predicted = std::atan(double(mu)) * 180 / M_PI;
        std::printf("mu %.1f: pile angle %.2f +- %.2f deg (SE over %d seeds), predicted atan(mu) = %.2f\n", mu, m, se,
                    kSeeds, predicted);
        EXPECT_GT(m, predicted - kT * se) << "mu " << mu << ": flatter than the Coulomb angle";
        EXPECT_GT(m, previous) << "the angle must grow with mu";
        previous = m;
    }
}
