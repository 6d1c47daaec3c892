// The habit table of docs/flakes.md (radius 100, α = 1 unless noted): fill
// fraction = ice cells / full hexagon of the same radius, 3R(R+1) + 1.
// The table quotes "~" values to two decimals; we accept ± 0.01 (one unit in
// the last quoted digit). Ranges ("0.5–0.65") are checked as given, at the
// table's two ends β = 0.5 and β = 0.6.
#include "flakes/flake_growth.h"

#include <gtest/gtest.h>

using namespace snowfx::plugin::flakes;

namespace {
struct Shape { const char* name; double alpha, beta, gamma, lo, hi; };
}

TEST(FlakeShapes, FillFractionsOfTheShapeTable) {
    const Shape table[] = {
        {"perfect hexagonal plate", 1, 0.0, 1, 1.0, 1.0},
        {"stellar dendrite, broad side branches", 1, 0.35, 0.001, 0.29, 0.31},
        {"classic stellar dendrite", 1, 0.4, 0.001, 0.26, 0.28},
        {"fern dendrite", 1, 0.4, 0.0001, 0.17, 0.19},
        {"sectored plate (beta 0.5)", 1, 0.5, 0.01, 0.5, 0.65},
        {"sectored plate (beta 0.6)", 1, 0.6, 0.01, 0.5, 0.65},
        {"stellar plate, six broad blades", 1, 0.8, 0.002, 0.27, 0.29},
        {"plate full of holes and ring ridges", 1, 0.95, 0, 0.63, 0.65},
        {"alpha 0.500 dendrite", 0.5, 0.4, 0.0001, 0.18, 0.20},
        {"alpha 0.501 dendrite", 0.501, 0.4, 0.0001, 0.18, 0.20},
        {"alpha 0.502 dendrite", 0.502, 0.4, 0.0001, 0.18, 0.20},
    };
    for (const Shape& s : table) {
        GrowthParams p;
        p.alpha = s.alpha; p.beta = s.beta; p.gamma = s.gamma; p.radius = 100;
        FlakeField f = grow_flake(p);
        EXPECT_TRUE(f.reached_boundary()) << s.name;
        EXPECT_GE(f.fill_fraction(), s.lo) << s.name;
        EXPECT_LE(f.fill_fraction(), s.hi) << s.name;
    }
}

// α ± 0.001: same outline and growth speed, different side branches
// (docs/flakes.md, Variations). We check the speed (steps
// within 1 %) and that the ice masks differ substantially.
TEST(FlakeShapes, AlphaStepsKeepSpeedChangeBranches) {
    GrowthParams p;
    p.alpha = 0.5; p.beta = 0.4; p.gamma = 0.0001; p.radius = 100;
    FlakeField a = grow_flake(p);
    p.alpha = 0.502;
    FlakeField b = grow_flake(p);
    EXPECT_NEAR(double(b.steps()), double(a.steps()), 0.01 * a.steps());
    int64_t both = 0, either = 0;
    for (int q = -120; q <= 120; ++q)
        for (int r = -120; r <= 120; ++r) {
            both += a.ice(q, r) && b.ice(q, r);
            either += a.ice(q, r) || b.ice(q, r);
        }
    const double overlap = double(both) / double(either);
    EXPECT_LT(overlap, 0.9);
    EXPECT_GT(overlap, 0.3);
    std::printf("alpha 0.500 vs 0.502: ice overlap (intersection / union) %.2f, steps %d vs %d\n", overlap, a.steps(), b.steps());
}
