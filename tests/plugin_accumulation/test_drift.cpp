// Wind redistribution of lying snow: mass, downwind asymmetry, symmetry without wind.
#include "accumulation/drift.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::plugin::accumulation::test;

namespace {

double centroid_x(const Heightfield& f) {
    double m = 0, mx = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double d = f.depth(f.index(i, j));
            m += d; mx += d * (f.x0() + i * f.dx());
        }
    return mx / m;
}

// Mean surface slope (degrees) along the centre row between the pile's
// outer edge and its top, on the -x (upwind) or +x (downwind) side.
double flank_angle(const Heightfield& f, int side) {
    const int j = f.nz() / 2;
    int peak = 0;
    for (int i = 0; i < f.nx(); ++i)
        if (f.surface(f.index(i, j)) > f.surface(f.index(peak, j))) peak = i;
    int edge = peak;
    while (edge + side >= 0 && edge + side < f.nx() && f.depth(f.index(edge + side, j)) > 1e-4) edge += side;
    const double rise = f.surface(f.index(peak, j)) - f.surface(f.index(edge, j));
    return deg(std::atan(rise / (std::abs(edge - peak) * f.dx())));
}

}  // namespace

TEST(Drift, WindMakesAGentleLeeSlopeAndConservesMass) {
    Heightfield f = flat_field(121, 0.05);
    ReposeSettings r;
    r.angle_deg = 40;
    pour_pile(f, r, 0.3, 30);
    const int64_t before = f.total_snow();
    const double c0 = centroid_x(f);
    EXPECT_NEAR(flank_angle(f, -1), flank_angle(f, +1), 0.5) << "the pile should start symmetric";

    DriftSettings d;
    d.wind_x = 1; d.wind_z = 0;
    d.threshold_deg = 15;
    DriftSolver drift;
    ReposeSolver repose;
    int64_t moved = 0;
    for (int k = 0; k < 3000; ++k) {
        moved += drift.sweep(f, d);
        repose.stabilise(f, r);
    }
    ASSERT_GT(moved, 0);
    EXPECT_EQ(f.total_snow(), before);
    for (int64_t q : f.snow()) ASSERT_GE(q, 0);
    EXPECT_GT(centroid_x(f) - c0, f.dx()) << "snow did not move downwind";  // 0 exactly without wind
    const double upwind = flank_angle(f, -1), downwind = flank_angle(f, +1);
    EXPECT_LT(downwind, d.threshold_deg + 2.0);
    EXPECT_GT(upwind, downwind + 10.0) << "expected a steep windward and a gentle lee slope";
}

TEST(Drift, NoWindGivesAMirrorSymmetricPile) {
    // Without wind nothing drifts; the pile is symmetric up to the random
    // ways its grains rolled: the centre of mass within a tenth of a cell of
    // the pour point, and as wide along x as along z.
    Heightfield f = flat_field(81, 0.05);
    ReposeSettings r;
    r.angle_deg = 35;
    pour_pile(f, r, 0.2, 30);
    double max_depth = 0, m = 0, mz = 0, spread_x = 0, spread_z = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double d = f.depth(f.index(i, j)), x = f.x0() + i * f.dx(), z = f.z0() + j * f.dx();
            max_depth = std::max(max_depth, d);
            m += d; mz += d * z; spread_x += d * x * x; spread_z += d * z * z;
        }
    ASSERT_GT(max_depth, 0.1);
    EXPECT_NEAR(centroid_x(f), 0.0, 0.1 * f.dx());
    EXPECT_NEAR(mz / m, 0.0, 0.1 * f.dx());
    EXPECT_NEAR(spread_x / spread_z, 1.0, 0.02);
}
