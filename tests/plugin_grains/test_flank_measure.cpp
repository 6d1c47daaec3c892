// The flank measure the pile-angle surveys read (pile_shapes.h flank_angle:
// the top grain of each 2 r square column, a least-squares line per
// azimuthal sector over the flank) reads a pile whose true angle is known,
// a cone carved from packed fill (pile_shapes.h packed_shape, nothing
// settled), at that angle.
//
// Bound: 1°, half of the ±2° that issue 26 allows an accumulation pile
// around its repose angle, so that the measure's own error takes at most
// half of any pile tolerance built on it. Plus the statistical part:
// Student's t (99 %, kSeeds - 1 degrees of freedom) times the standard
// error of the mean over the seeds (independent carvings), measured here.
// The older measure (grain_scenes.h pile_angle) reads a carved 42° cone at
// 36.4 ± 0.8° (docs/grains.md) and fails this bound (printed beside).
// The same piles placed 1e4 m out, with up along y and along z (the frame
// passed to flank_angle), meet the same bound: far out the positions are
// rounded to half an ulp (0.49 mm), which the measure must not turn into
// degrees.
#include "grain_scenes.h"
#include "pile_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

constexpr float kR = 0.01f;
constexpr int kGrains = 2000, kSeeds = 4;
constexpr double kT = 5.841;  // t(0.995, 3)
constexpr double kBoundDeg = 1.0;

struct Reading {
    double mean = 0, se = 0;
};

Reading mean_se(const std::vector<double>& v) {
    Reading out;
    for (double a : v) out.mean += a;
    out.mean /= double(v.size());
    double s = 0;
    for (double a : v) s += (a - out.mean) * (a - out.mean);
    out.se = std::sqrt(s / double(v.size() - 1) / double(v.size()));
    return out;
}

class FlankMeasure : public ::testing::TestWithParam<double> {};

TEST_P(FlankMeasure, ACarvedConeReadsAtItsOwnAngle) {
    const double angle = GetParam();
    grains_test::PileShape shape{grains_test::PileShape::Cone, float(angle)};
    const grains_test::PileFrame far[2] = {{glm::vec3(1e4f, 0.0f, -1e4f), glm::vec3(0, 1, 0)},
                                           {glm::vec3(-37.0f, 1e4f, 1e4f), glm::vec3(0, 0, 1)}};
    std::vector<double> flank, old, flank_far[2];
    for (int k = 0; k < kSeeds; ++k) {
        const std::vector<glm::vec3> pile = grains_test::packed_shape(shape, kGrains, kR, uint64_t(11 + k));
        ASSERT_GT(pile.size(), size_t(kGrains / 2)) << "the carving kept too few grains to measure";
        flank.push_back(grains_test::flank_angle(pile, kR).mean_deg);
        old.push_back(grains_test::pile_angle(pile, kR).mean_deg);
        for (int f = 0; f < 2; ++f) {
            std::vector<glm::vec3> placed;
            for (const glm::vec3& p : pile) placed.push_back(far[f].world(p));
            flank_far[f].push_back(grains_test::flank_angle(placed, kR, far[f]).mean_deg);
        }
    }
    const Reading f = mean_se(flank), o = mean_se(old);
    std::printf("carved %.0f deg cone, %d seeds: flank_angle %.2f +- %.2f deg, pile_angle %.2f +- %.2f deg\n", angle,
                kSeeds, f.mean, f.se, o.mean, o.se);
    EXPECT_LE(std::abs(f.mean - angle), kBoundDeg + kT * f.se);
    for (int k = 0; k < 2; ++k) {
        const Reading g = mean_se(flank_far[k]);
        std::printf("  the same piles 1e4 m out, up along %s: flank_angle %.2f +- %.2f deg\n", k ? "z" : "y", g.mean, g.se);
        EXPECT_LE(std::abs(g.mean - angle), kBoundDeg + kT * g.se) << "up along " << (k ? "z" : "y") << ", 1e4 m out";
    }
}

INSTANTIATE_TEST_SUITE_P(Cones, FlankMeasure, ::testing::Values(30.0, 42.0, 48.0), [](const auto& info) {
    return "cone" + std::to_string(int(info.param));
});

}  // namespace
