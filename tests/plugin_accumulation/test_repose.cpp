// Angle-of-repose relaxation: pile angle, slope bound, levelling, mass.
#include "helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace snowfx::accumulation;
using namespace snowfx::accumulation::test;

namespace {

double max_edge_gradient(const Heightfield& f) {
    double g = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            if (i + 1 < f.nx()) g = std::max(g, edge_gradient_x(f, i, j));
            if (j + 1 < f.nz()) g = std::max(g, edge_gradient_z(f, i, j));
        }
    return g;
}

// Least-squares slope of surface height against radius, over nodes whose
// radius lies in [r0, r1] and carry snow (the flank of the pile).
double flank_slope(const Heightfield& f, double r0, double r1) {
    const double cx = 0.5 * (f.x0() + f.x1()), cz = 0.5 * (f.z0() + f.z1());
    double sr = 0, sh = 0, srr = 0, srh = 0; int n = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double r = std::hypot(f.x0() + i * f.dx() - cx, f.z0() + j * f.dx() - cz);
            const size_t k = f.index(i, j);
            if (r < r0 || r > r1 || f.snow()[k] == 0) continue;
            const double h = f.surface(k);
            sr += r; sh += h; srr += r * r; srh += r * h; ++n;
        }
    return -(n * srh - sr * sh) / (n * srr - sr * sr);
}

double pile_radius(const Heightfield& f) {
    const double cx = 0.5 * (f.x0() + f.x1()), cz = 0.5 * (f.z0() + f.z1());
    double r = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i)
            if (f.depth(f.index(i, j)) > 1e-4)
                r = std::max(r, std::hypot(f.x0() + i * f.dx() - cx, f.z0() + j * f.dx() - cz));
    return r;
}

}  // namespace

class ReposePile : public ::testing::TestWithParam<double> {};

TEST_P(ReposePile, FlankAngleIsTheReposeAngleAndNoSlopeExceedsIt) {
    const double angle = GetParam();
    Heightfield f = flat_field(81, 0.05);
    ReposeSettings r;
    r.angle_deg = angle;
    pour_pile(f, r, 0.4, 40);
    const double radius = pile_radius(f);
    ASSERT_GT(radius, 0.5) << "the pile did not spread: the test needs a flank to measure";
    ASSERT_LT(radius, 1.9) << "the pile reached the border";
    const double flank = deg(std::atan(flank_slope(f, 0.25 * radius, 0.75 * radius)));
    EXPECT_NEAR(flank, angle, 2.0);
    EXPECT_LE(deg(std::atan(max_edge_gradient(f))), angle + 1.0);
}

INSTANTIATE_TEST_SUITE_P(Angles, ReposePile, ::testing::Values(30.0, 40.0, 50.0));

TEST(Repose, ConservesMassExactly) {
    Heightfield f = flat_field(41, 0.05);
    for (int k = 0; k < 200; ++k) f.deposit(-0.5 + 0.005 * k, 0.3 * std::sin(0.1 * k), 30000000 + 100000 * k);
    f.refresh_top();
    const int64_t before = f.total_snow();
    ReposeSettings r;
    r.angle_deg = 35;
    ReposeSolver s;
    const int sweeps = s.relax(f, r, 5000, 0);
    EXPECT_GT(sweeps, 5) << "nothing moved: the test did not exercise the solver";
    EXPECT_EQ(f.total_snow(), before);
    for (int64_t q : f.snow()) ASSERT_GE(q, 0);
}

TEST(Repose, AngleZeroLevelsLikeWater) {
    // A V-shaped valley with a lumpy snow load: at angle 0 the snow surface
    // becomes a level pool where there is snow.
    Heightfield f(61, 21, -1.5, -0.5, 0.05);
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) f.ground()[f.index(i, j)] = float(0.3 * std::fabs(f.x0() + i * f.dx()));
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 20; i <= 40; ++i) f.snow()[f.index(i, j)] = int64_t((0.05 + 0.04 * ((i * 7 + j * 3) % 5)) / Heightfield::kQuantum);
    f.refresh_top();
    const int64_t before = f.total_snow();
    ReposeSettings r;
    r.angle_deg = 0;
    ReposeSolver s;
    s.relax(f, r, 100000, 0);
    EXPECT_EQ(f.total_snow(), before);
    double lo = 1e9, hi = -1e9;
    for (size_t k = 0; k < f.size(); ++k)
        if (f.depth(k) > 1e-3) { lo = std::min(lo, f.surface(k)); hi = std::max(hi, f.surface(k)); }
    EXPECT_LT(hi - lo, 1e-3) << "snow surface not level: " << lo << " .. " << hi;
}
