// Exact angle-of-repose stabilisation: pile angle, the slope bound after
// every placement, any starting shape, raised tops and thin walls, borders,
// levelling, mass.
#include "helpers.h"
#include "snowfx/common/constants.h"

#include "accumulation/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::plugin::accumulation::test;

namespace {

int64_t quanta(const Heightfield& f, double m3) { return int64_t(m3 / (Heightfield::kQuantum * f.cell_area())); }

// The solver's bound, tan(angle), plus the rounding of heights to quanta
// (a few nm per cell) that measuring in metres sees.
double bound(double angle_deg, const Heightfield& f) { return std::tan(angle_deg * snowfx::common::kPi / 180.0) + 4e-9 / f.dx(); }

// Potential energy of the snow (per unit density and g): sum of depth times
// the height of its centre. Snow that moves downhill lowers it.
double snow_energy(const Heightfield& f) {
    double e = 0;
    for (size_t k = 0; k < f.size(); ++k) e += f.depth(k) * (f.ground()[k] + 0.5 * f.depth(k));
    return e * f.cell_area();
}

}  // namespace

class ReposePile : public ::testing::TestWithParam<double> {};

// Snow poured on one node, portion by portion: after every portion no slope
// is steeper than the angle, and the pile's flank stands at it.
TEST_P(ReposePile, FlankAngleIsTheReposeAngleAndNoSlopeIsEverSteeper) {
    const double angle = GetParam();
    Heightfield f = flat_field(101, 0.03);
    ReposeSettings r;
    r.angle_deg = angle;
    ReposeSolver solver;
    const size_t centre = f.index(50, 50);
    double worst = 0;
    for (int p = 0; p < 60; ++p) {
        solver.queue(f, centre, quanta(f, 0.3 / 60));
        solver.place(f, r);
        worst = std::max(worst, max_snow_slope(f));
    }
    EXPECT_LE(worst, bound(angle, f)) << "slope " << deg(std::atan(worst));
    EXPECT_NEAR(pile_flank_deg(f), angle, 2.0);
    EXPECT_EQ(f.total_snow(), 60 * quanta(f, 0.3 / 60));
}

INSTANTIATE_TEST_SUITE_P(Angles, ReposePile, ::testing::Values(15.0, 30.0, 40.0, 50.0, 65.0));

TEST(Repose, AnyStartingSnowBecomesStableAndMovesOnlyDownhill) {
    // Hills (far from the origin, 1 km up) under random columns and slabs of
    // snow far steeper than the angle; at three angles.
    for (double angle : {30.0, 45.0, 60.0}) {
        Heightfield f = field_of(80, 0.04, 1.0e4, -3.0e3, [](double x, double z) {
            return 1000.0 + 0.3 * std::sin(3.0 * x) * std::cos(2.0 * z);
        });
        StreamRng rng(11, 0, uint64_t(angle));
        for (int c = 0; c < 40; ++c) {
            const int i = int(rng.uniform() * 80), j = int(rng.uniform() * 80), w = 1 + int(rng.uniform() * 6);
            const int64_t q = int64_t((0.05 + 0.6 * rng.uniform()) / Heightfield::kQuantum);
            for (int b = j; b < std::min(80, j + w); ++b)
                for (int a = i; a < std::min(80, i + w); ++a) f.snow()[f.index(a, b)] += q;
        }
        f.refresh_top();
        const int64_t before = f.total_snow();
        const double e0 = snow_energy(f);
        ReposeSettings r;
        r.angle_deg = angle;
        ReposeSolver solver;
        EXPECT_EQ(solver.stabilise(f, r), 0) << "closed border: nothing leaves";
        EXPECT_EQ(f.total_snow(), before);
        for (int64_t q : f.snow()) ASSERT_GE(q, 0);
        EXPECT_LE(max_snow_slope(f), bound(angle, f)) << "angle " << angle;
        EXPECT_LT(snow_energy(f), e0) << "snow did not move down";
        // Already stable: nothing moves.
        const auto settled = f.snow();
        solver.stabilise(f, r);
        EXPECT_TRUE(f.snow() == settled);
    }
}

TEST(Repose, SnowOnARaisedTopSpillsOverTheRimAtTheAngle) {
    // A 1.2 m square block 1 m high on flat ground; snow poured evenly over
    // the whole field in portions. The block's side is not a snow slope: the
    // top's snow rises from the rim at the angle, the excess falls off (and
    // the drift it makes against the block stays below the top).
    for (double angle : {35.0, 50.0}) {
        Heightfield f = field_of(121, 0.025, -1.5, -1.5, [](double x, double z) {
            return std::fabs(x) <= 0.6 && std::fabs(z) <= 0.6 ? 1.0 : 0.0;
        });
        ReposeSettings r;
        r.angle_deg = angle;
        ReposeSolver solver;
        for (int p = 0; p < 30; ++p) {  // 0.3 m of snow over the field
            for (size_t k = 0; k < f.size(); ++k) solver.queue(f, k, int64_t(0.01 / Heightfield::kQuantum));
            solver.place(f, r);
            ASSERT_LE(max_snow_slope(f), bound(angle, f));
        }
        EXPECT_NEAR(rim_flank_deg(f, -0.6, 0.6, -0.6, 0.6, 1.0), angle, 2.0);
        // The middle of the top keeps the full depth; the rim holds a rim's worth.
        EXPECT_NEAR(f.depth(f.index(60, 60)), 0.3, 1e-6);
        EXPECT_LE(f.depth(f.index(60, 36)), std::tan(angle * snowfx::common::kPi / 180.0) * f.dx() * 1.001);
    }
}

TEST(Repose, SnowDoesNotCrossAWallOneNodeThick) {
    // A wall one node thick and 0.5 m high, straight or a diagonal staircase
    // (nodes touching only at corners): snow poured on one side never
    // appears on the other.
    for (bool staircase : {false, true}) {
        Heightfield f = field_of(61, 0.02, 0, 0, [](double, double) { return 0.0; });
        for (int j = 0; j < f.nz(); ++j) {
            const int i = staircase ? std::min(f.nx() - 1, 20 + j / 2) : 30;
            f.ground()[f.index(i, j)] = 0.5f;
            if (staircase && j % 2 == 1) f.ground()[f.index(std::min(f.nx() - 1, i + 1), j)] = 0.5f;
        }
        f.refresh_top();
        ReposeSettings r;
        r.angle_deg = 40;
        ReposeSolver solver;
        for (int p = 0; p < 40; ++p) {
            solver.queue(f, f.index(5, 30), quanta(f, 0.003));
            solver.place(f, r);
        }
        double far_side = 0, top = 0;
        for (int j = 0; j < f.nz(); ++j)
            for (int i = 0; i < f.nx(); ++i) {
                const size_t k = f.index(i, j);
                if (f.ground()[k] > 0) continue;
                const int wall = staircase ? 20 + j / 2 : 30;
                (i > wall ? far_side : top) += f.depth(k);
            }
        ASSERT_GT(top, 1.0) << "the pile did not form";
        EXPECT_EQ(far_side, 0.0) << (staircase ? "staircase" : "straight") << " wall leaked";
    }
}

TEST(Repose, AnOpenBorderCountsTheSnowThatLeaves) {
    // Snow poured next to the border: closed, it leans on the edge and stays;
    // open, what slides over the edge is counted, to the quantum.
    for (bool open : {false, true}) {
        Heightfield f = flat_field(41, 0.02);
        ReposeSettings r;
        r.angle_deg = 40;
        r.open_border = open;
        ReposeSolver solver;
        int64_t poured = 0, left = 0;
        for (int p = 0; p < 50; ++p) {
            solver.queue(f, f.index(1, 20), quanta(f, 0.0004));
            poured += quanta(f, 0.0004);
            left += solver.place(f, r);
            ASSERT_LE(max_snow_slope(f), bound(40, f));
        }
        EXPECT_EQ(f.total_snow() + left, poured);
        if (open) {
            EXPECT_GT(left, poured / 10);
            EXPECT_LE(f.depth(f.index(0, 20)), std::tan(40 * snowfx::common::kPi / 180.0) * f.dx() * 1.001);
        } else {
            EXPECT_EQ(left, 0);
        }
    }
}
