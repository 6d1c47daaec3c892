// The slope limit (SolverSettings::max_slope, grains/pbd_slope_limit.cpp;
// off by default): with it at a repose preset's angle, piles of the preset
// built as a poured stream (grains/grain_emitter.h), a packed 68° or 80°
// cone or a packed column (height = 2 radius) settle within 4 s and none
// keeps a flank steeper than the angle. This is the limit's guarantee, not
// issue 26 part 4's requirement (the flank at the angle from every shape,
// at default settings), which is not met: docs/grains-piles.md and docs/grains-projection.md.
//
// Flank: grain_scenes.h pile_angle (per azimuthal sector, a least-squares
// line through the top profile between 20 % and 80 % of the peak; the mean
// over 8 sectors), as the survey survey_plugin_grains_shapes reports it.
// Tolerance: Student's t (99 %, kSeeds - 1 degrees of freedom) times the
// standard error of the mean over the seeds (independent piles), measured
// here.
#include "pile_shapes.h"

#include "grains/grains_generator.h"
#include "grains/repose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.01f;
constexpr int kGrains = 400, kSeeds = 4;
constexpr double kT = 5.841;  // t(0.995, 3)
constexpr float kMaxS = 4.0f;
constexpr double kSteepMargin = 5.0;  // degrees (printed: grains asleep on a steeper surface)

struct Case {
    const char* preset;
    const char* shape;
};

class PileShapes : public ::testing::TestWithParam<Case> {};

TEST_P(PileShapes, SlopeLimitLeavesNoFlankSteeperThanThePresetAngle) {
    const ReposePreset& preset = repose_preset(GetParam().preset);
    grains_test::PileShape shape;
    ASSERT_TRUE(grains_test::parse_shape(GetParam().shape, shape)) << GetParam().shape;
    std::vector<double> a;
    for (int k = 0; k < kSeeds; ++k) {
        SolverSettings s = default_settings();
        apply(preset, s);
        s.max_slope = glm::radians(preset.angle_deg);
        GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
        const grains_test::PileRun run = grains_test::run_pile(solver, shape, kGrains, kR, kDefaultDt, kMaxS,
                                                               uint64_t(31 + k), preset.angle_deg + kSteepMargin);
        std::printf("%s %s seed %d: %.1f deg, peak %.3f m, settled at %.2f s, asleep beyond %.0f deg: %zu\n",
                    preset.name.c_str(), shape.name().c_str(), 31 + k, run.angle_deg, run.peak, run.settled_s,
                    preset.angle_deg + kSteepMargin, run.steep_asleep_max);
        EXPECT_GT(run.settled_s, 0) << preset.name << " " << shape.name() << " seed " << 31 + k
                                    << ": not settled within " << kMaxS << " s";
        a.push_back(run.angle_deg);
    }
    double m = 0, v = 0;
    for (double x : a) m += x;
    m /= kSeeds;
    for (double x : a) v += (x - m) * (x - m);
    const double se = std::sqrt(v / (kSeeds - 1) / kSeeds);
    std::printf("%s %s: flank %.2f +- %.2f deg (SE over %d seeds), target %.1f\n", preset.name.c_str(),
                shape.name().c_str(), m, se, kSeeds, preset.angle_deg);
    EXPECT_LE(m, preset.angle_deg + kT * se) << preset.name << " " << shape.name();
}

// sleep_on_steep = false: no grain falls asleep in a substep that found it
// on a free surface steeper than the limit (the solver's own estimate,
// GrainSolver::on_steep_surface). A packed 68° cone of the granular preset
// under the limit at 42°; with sleep_on_steep (the default) such grains
// do fall asleep there, which the second half checks, so the count can fail.
TEST(PileShapesSleep, NoGrainSleepsOnASurfaceTheLimitReadsOverSteep) {
    grains_test::PileShape cone;
    ASSERT_TRUE(grains_test::parse_shape("cone68", cone));
    const std::vector<glm::vec3> packed = grains_test::packed_shape(cone, kGrains, kR, 31);
    size_t counts[2] = {0, 0};
    for (int sleep_on_steep = 0; sleep_on_steep < 2; ++sleep_on_steep) {
        SolverSettings s = default_settings();
        apply(repose_preset("granular"), s);
        s.max_slope = glm::radians(42.0f);
        s.sleep_on_steep = sleep_on_steep != 0;
        GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
        for (auto& p : packed) solver.add_grain(p, kR);
        size_t asleep = 0;
        for (int k = 0; k < int(1.5f / kDefaultDt); ++k) {
            solver.substep(kDefaultDt);
            for (size_t i = 0; i < solver.size(); ++i)
                counts[sleep_on_steep] += solver.asleep()[i] && solver.on_steep_surface()[i];
        }
        for (uint8_t a : solver.asleep()) asleep += a;
        std::printf("sleep_on_steep %d: %zu grains, %zu asleep after 1.5 s; asleep on a steep surface: %zu grain-substeps\n",
                    sleep_on_steep, solver.size(), asleep, counts[sleep_on_steep]);
    }
    EXPECT_EQ(counts[0], 0u);
    EXPECT_GT(counts[1], 0u) << "the check found nothing with sleeping on steep surfaces allowed";
}

// slide_depth and slide_cohesion (pbd_slope_limit.cpp): a packed column
// (height = 2 radius) of the granular preset under the limit at 42°, its
// failing layer sliding at μk with no sleep on steep surfaces, stands
// (cohesion holds the surface grains against its side); with a failing
// layer three grains thick and without cohesion it slumps: its peak drops
// and its grains spread out. Measured on both in the same run, per seed;
// the difference of the means must exceed t99 x its standard error.
TEST(PileShapesSlideLayer, AThickCohesionFreeFailingLayerSlumpsAPackedColumn) {
    grains_test::PileShape column;
    ASSERT_TRUE(grains_test::parse_shape("column20", column));
    constexpr int kColumnSeeds = 5;
    constexpr double kT4 = 4.604;  // t(0.995, 4)
    std::vector<double> peak[2], spread[2];
    for (int thick = 0; thick < 2; ++thick)
        for (int k = 0; k < kColumnSeeds; ++k) {
            SolverSettings s = default_settings();
            apply(repose_preset("granular"), s);
            s.max_slope = glm::radians(42.0f);
            s.slide_friction = 0.6f;
            s.sleep_on_steep = false;
            s.slide_depth = thick ? 2 : 0;
            s.slide_cohesion = !thick;
            GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
            const grains_test::PileRun run =
                grains_test::run_pile(solver, column, kGrains, kR, kDefaultDt, kMaxS, uint64_t(31 + k), 47.0);
            double r2 = 0;
            for (auto& p : solver.positions()) r2 += double(p.x) * p.x + double(p.z) * p.z;
            peak[thick].push_back(run.peak);
            spread[thick].push_back(std::sqrt(r2 / double(solver.size())));
            std::printf("column, failing layer %s: seed %d: peak %.3f m, rms radius %.3f m, flank %.1f deg\n",
                        thick ? "3 grains, no cohesion" : "1 grain, cohesion", 31 + k, run.peak, spread[thick].back(),
                        run.angle_deg);
        }
    auto mean_se = [](const std::vector<double>& a, const std::vector<double>& b, double& se) {
        double m = 0, v = 0;
        std::vector<double> d;
        for (size_t i = 0; i < a.size(); ++i) d.push_back(a[i] - b[i]), m += d.back();
        m /= double(d.size());
        for (double x : d) v += (x - m) * (x - m);
        se = std::sqrt(v / double(d.size() - 1) / double(d.size()));
        return m;
    };
    double se_peak, se_spread;
    const double drop = mean_se(peak[0], peak[1], se_peak), out = mean_se(spread[1], spread[0], se_spread);
    std::printf("thick cohesion-free layer: peak lower by %.4f +- %.4f m, rms radius larger by %.4f +- %.4f m\n", drop,
                se_peak, out, se_spread);
    EXPECT_GT(drop, kT4 * se_peak);
    EXPECT_GT(out, kT4 * se_spread);
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (const char* p : {"coarse", "granular", "fine"})
        for (const char* s : {"emit", "cone68", "cone80", "column20"}) out.push_back({p, s});
    return out;
}

INSTANTIATE_TEST_SUITE_P(Repose, PileShapes, ::testing::ValuesIn(cases()), [](const auto& info) {
    return std::string(info.param.preset) + "_" + info.param.shape;
});

}  // namespace
