// Piles poured on the ground (snow-physics.md check 6: deposit on a point
// until steady): the flank angle follows the friction coefficient.
//
// Prediction: a pile poured from above fails by its surface layer sliding
// over the grains beneath, so its flank stands at the Coulomb angle of the
// grain-grain contact, tan θ = μ (the "sliding-limited" repose of
// Nedderman, Statics and kinematics of granular materials, 1992;
// the PBD friction here is exact Coulomb per contact, see pbd_solver.h).
// This holds while sliding is the cheapest failure mode. From μ ≈ 0.4 on
// rolling is: grains that rest on a single contact roll over it, resisted
// only by the rolling resistance μr (default 0.1), and the angle saturates
// near 30° (Zhou et al. 1999, Physica A 269, "Rolling friction in the dynamic
// simulation of sandpile formation": the angle rises with μs and then levels
// off at a value set by μr). Survey (bench/bench_plugin_grains_pile, seeds 100-102, 1000 grains, defaults):
//   μ     0.1       0.2        0.3        0.5        0.7        1.0        1.5
//   θ     5.4±0.7   12.6±1.1   15.5±1.2   24.5±1.2   27.5±1.8   30.9±0.5   34.5±3.1
//   atan  5.7       11.3       16.7       26.6       35.0       45.0       56.3
// (seeds 1-4 at μ 0.5: 21.6±1.0, already 5 SE under atan μ: the start of the
// rolling-limited regime). That survey predates the host-friction fix of
// 2026-12-13 (the ground's friction is no longer divided by a grain's contact
// count, so pile toes no longer slide out): this test's seeds 1-4 now give
// 9.50±1.15, 16.19±0.98, 23.30±1.73 at μ 0.1, 0.2, 0.3, i.e. 3.3-5.0 SE above
// atan μ — inside the 99 % Student-t band of 4 seeds (t = 5.84) but a
// systematic offset, still open (issue #9). So the test checks tan θ = μ in the sliding regime,
// μ = 0.1, 0.2, 0.3 (no fitted constant), monotone growth, and μ = 0
// spreading flat.
//
// Angle measurement (grain_scenes.h pile_angle): per azimuthal sector, a
// least-squares line through the pile's top surface profile between 20 % and
// 80 % of the peak height; the pile's angle is the mean over 8 sectors. The
// tolerance is Student's t (99 %, n-1 degrees of freedom) times the standard
// error over the seeds.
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

TEST(GrainPile, AngleFollowsTheCoulombAngleOfTheFriction) {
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
        EXPECT_NEAR(m, predicted, kT * se) << "mu " << mu;
        EXPECT_GT(m, previous) << "the angle must grow with mu";
        previous = m;
    }
}
