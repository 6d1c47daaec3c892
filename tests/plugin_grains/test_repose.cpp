// Repose presets (grains/repose.h): a pile poured with a preset's settings
// stands at the preset's angle of repose (docs/cover.md check 6: deposit
// on a point until steady).
//
// The presets were calibrated on seeds 100-105 (repose.cpp); this
// test pours fresh seeds 11-15, so it checks that the calibration holds, not
// that it reproduces itself. Tolerance: Student's t (99 %, 4 degrees of
// freedom) times the standard error of the mean over the 5 seeds (the piles
// are independent; the 8 sectors of one pile are not). The two extremes are
// tested (coarse 39°, fine 48.5°).
#include "grain_scenes.h"
#include "splat_png.h"

#include "abi/generator.h"
#include "grains/repose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.01f;
constexpr int kGrains = 1000, kSeeds = 5;
constexpr double kT = 4.604;  // t(0.995, 4)

struct Angle {
    double mean, se;
};

Angle poured(const ReposePreset& preset) {
    std::vector<double> a;
    for (int k = 0; k < kSeeds; ++k) {
        SolverSettings s;
        apply(preset, s);
        s.damping = 1.0f;
        GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
        grains_test::pour_pile(solver, kGrains, kR, 1.0f / 400, 0.5f, uint64_t(k + 11));
        if (k == 0)
            grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/repose_" + preset.name + ".png",
                                      solver.positions(), solver.radii(), 2);
        // Cohesion pulls touching grains together against the projection:
        // cohesive piles may keep overlaps above the 5 % of dry piles
        // (test_pile.cpp).
        EXPECT_LT(grains_test::worst_overlap_fraction(solver.positions(), solver.radii()), 0.1) << preset.name;
        a.push_back(grains_test::pile_angle(solver.positions(), kR).mean_deg);
    }
    double m = 0, v = 0;
    for (double x : a) m += x;
    m /= kSeeds;
    for (double x : a) v += (x - m) * (x - m);
    return {m, std::sqrt(v / (kSeeds - 1) / kSeeds)};
}

}  // namespace

TEST(ReposePresets, PouredPilesStandAtThePresetAngles) {
    const ReposePreset &coarse = repose_preset("coarse"), &fine = repose_preset("fine");
    const Angle c = poured(coarse), f = poured(fine);
    for (auto [p, a] : {std::pair{&coarse, c}, std::pair{&fine, f}}) {
        std::printf("repose %s: pile angle %.2f +- %.2f deg (SE over %d seeds), target %.1f\n", p->name.c_str(), a.mean,
                    a.se, kSeeds, p->angle_deg);
        EXPECT_NEAR(a.mean, p->angle_deg, kT * a.se) << p->name;
    }
}

TEST(ReposePresets, UnknownPresetIsRejectedNamingTheParameter) {
    try {
        repose_preset("slush");
        ADD_FAILURE() << "accepted";
    } catch (const snowfx::plugin::InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("repose"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("coarse"), std::string::npos) << e.what();
    }
    float last = 0;
    for (auto& p : repose_presets()) {
        EXPECT_GT(p.angle_deg, last) << p.name << ": presets from the shallowest to the steepest";
        last = p.angle_deg;
        SolverSettings s;
        apply(p, s);
        EXPECT_NO_THROW(validate(s)) << p.name;
    }
}
