// Piles poured on the ground (docs/cover.md check 6: deposit on a point
// until steady): the flank angle follows the friction coefficient.
//
// Prediction: a pile poured from above fails by its surface layer sliding
// over the grains beneath, so its flank stands at the Coulomb angle of the
// grain-grain contact, tan θ = μ (the "sliding-limited" repose of Nedderman,
// Statics and kinematics of granular materials, 1992). That holds for grains
// that can rotate (SolverSettings::rotation, pbd_gauss_seidel.cpp: friction
// at the contact points, solid-sphere inertia) with rolling resisted as hard
// as sliding, μr = μ: a lone grain on a plane then starts to roll at the
// angle it starts to slide, and neither mechanism sets a different angle.
// Without rolling resistance spheres roll off and no pile stands (Zhou et
// al. 1999, Physica A 269; measured here 3-6 deg at μ 0.3, μr 0); with μr
// below μ the rolling limit caps the pile (μr 0.1: 16 deg at μ 0.5). The
// shock-propagation mass scale (stacking) is off: it makes the grains
// under the flank up to e^(k h / r) heavier, so a landing grain cannot
// displace them, and it alone raised these piles by 8-14 deg.
//
// Measured flank angles against atan μ, per model (survey_plugin_grains_pile,
// this test's seeds 1-4): the table in docs/grains.md, "Piles against the
// Coulomb angle".
// So the test asserts, at μ 0.1, 0.2, 0.3 and 0.5, |mean - atan μ| < 3 deg
// (the "few degrees", the model's tolerance) + t₉₉ SE (the
// statistics), and that frictionless grains spread flat. The offsets are
// systematic, not noise (interlocking; μ 0.2's is past the 3 deg and inside
// the bound only by its statistical term). The solver's defaults (no rotation,
// stacking 0.3: layers on slopes hold, test_seeded_layer_on_slope.cpp) pour
// steeper piles.
//
// Angle measurement (grain_scenes.h pile_angle): per azimuthal sector, a
// least-squares line through the pile's top surface profile between 20 % and
// 80 % of the peak height; the pile's angle is the mean over 8 sectors.
#include "grain_scenes.h"
#include "snowfx/common/constants.h"
#include "splat_png.h"

#include <gtest/gtest.h>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.01f;
constexpr int kGrains = 1000;

struct PileRun {
    double angle_deg;
    double overlap;
};

// Rotating grains, μr = μ, no stacking (see the top of this file).
SolverSettings pile_settings(float mu) {
    SolverSettings s;
    s.static_friction = s.kinetic_friction = s.rolling_resistance = mu;
    s.rotation = true;
    s.stacking = 0;
    s.damping = 1.0f;
    return s;
}

PileRun poured(float mu, uint64_t seed, const std::string& png = "") {
    GrainSolver solver(pile_settings(mu), std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    grains_test::pour_pile(solver, kGrains, kR, 1.0f / 400, 0.5f, seed);
    if (!png.empty())
        grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/" + png, solver.positions(), solver.radii(), 2);
    return {grains_test::pile_angle(solver.positions(), kR).mean_deg,
            grains_test::worst_overlap_fraction(solver.positions(), solver.radii())};
}

}  // namespace

TEST(GrainPile, FrictionlessGrainsSpreadFlat) {
    GrainSolver solver(pile_settings(0), std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    grains_test::pour_pile(solver, kGrains, kR, 1.0f / 400, 0.5f, 1);
    grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/pile_frictionless.png", solver.positions(),
                              solver.radii(), 2);
    auto a = grains_test::pile_angle(solver.positions(), kR);
    EXPECT_LT(a.peak, 2.5 * 2 * kR) << "more than two layers high";
    EXPECT_LT(a.mean_deg, 3.0);
}

// One test per μ (each about 20 s on one core).
class GrainPileAngle : public testing::TestWithParam<float> {};

TEST_P(GrainPileAngle, MatchesTheCoulombAngle) {
    // Student's t, 99 % two-sided, 3 degrees of freedom (4 seeds).
    constexpr int kSeeds = 4;
    constexpr double kT = 5.841;
    const float mu = GetParam();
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
    const double predicted = std::atan(double(mu)) * 180 / snowfx::common::kPi;
    std::printf("mu %.1f: pile angle %.2f +- %.2f deg (SE over %d seeds), predicted atan(mu) = %.2f\n", mu, m, se,
                kSeeds, predicted);
    EXPECT_LT(std::abs(m - predicted), 3.0 + kT * se) << "mu " << mu << ": not at the Coulomb angle atan(mu)";
}

INSTANTIATE_TEST_SUITE_P(Friction, GrainPileAngle, testing::Values(0.1f, 0.2f, 0.3f, 0.5f));
