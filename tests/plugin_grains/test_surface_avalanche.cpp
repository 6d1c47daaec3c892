// The avalanche projection (grains/surface_avalanche.h) on its own, without
// the solver: a packed column and a packed 80° cone of resting grains, far
// steeper than the angle, projected once. Its guarantee: afterwards no
// column of the height map is steeper than tan θr against a neighbour by
// more than one grain's share of a column's height (the rounding to whole
// grains), the grains keep their count, none overlaps another or the host.
// Both height measures (mass, surface: surface_avalanche.h) are checked,
// each against the same measure after. Checked with the ground's normal along y at the origin, along x 100 m
// away, and along y and along z 1e4 m away (the projection works in the
// frame of `up`, not of the axes). Far out the positions themselves are
// floats: at 1e4 m a coordinate is rounded to half an ulp (0.49 mm, a
// twentieth of a radius), so both bounds widen by what that rounding can
// do (below), not by a tuned margin.
#include "grains/host_collision.h"
#include "grains/surface_avalanche.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.01f;

struct Frame {
    glm::vec3 origin, up, e1, e2;
};

// Grains on a simple cubic lattice of spacing 2 r (touching), inside a
// solid of revolution about `up` through the origin: radius at height h
// given by `radius_at` (negative: nothing), at rest on the ground plane.
template <class F>
std::vector<glm::vec3> lattice(const Frame& f, int layers, float base, F radius_at) {
    std::vector<glm::vec3> out;
    const int n = int(base / (2 * kR)) + 1;
    for (int j = 0; j < layers; ++j) {
        const float h = kR + 2 * kR * float(j), rad = radius_at(h);
        for (int i = -n; i <= n; ++i)
            for (int k = -n; k <= n; ++k) {
                const float a = 2 * kR * float(i), b = 2 * kR * float(k);
                if (rad >= 0 && a * a + b * b <= rad * rad) out.push_back(f.origin + f.e1 * a + f.e2 * b + f.up * h);
            }
    }
    return out;
}

// The spacing of floats around the frame's largest coordinate (m).
float ulp_at(const Frame& f) {
    const float m = std::max({std::abs(f.origin.x), std::abs(f.origin.y), std::abs(f.origin.z), 1.0f}) + 1.0f;
    return std::nextafter(m, 2 * m) - m;
}

// How a moved grain rests: the grains it touches (centres within 2 r plus
// a hundredth of a radius and the rounding) lower than it along up, or the
// ground. Returns the moved grains on fewer than three such supports and
// not on the ground.
size_t loosely_held(const Frame& f, const std::vector<glm::vec3>& x, const std::vector<uint32_t>& moved, float tol) {
    size_t loose = 0;
    for (uint32_t i : moved) {
        const float hi = glm::dot(x[i] - f.origin, f.up);
        if (hi < kR + tol) continue;  // on the ground
        int below = 0;
        for (size_t j = 0; j < x.size(); ++j)
            if (j != i && glm::length(x[j] - x[i]) < 2 * kR + tol && glm::dot(x[j] - f.origin, f.up) < hi) ++below;
        loose += below < 3;
    }
    return loose;
}

// The projection's settings for the lattice piles: the granular preset's
// 42°, columns four radii wide, grains at rest below 0.3 m/s.
AvalancheSettings lattice_settings(AvalancheSettings::Height height, float pocket) {
    AvalancheSettings s;
    s.tan_angle = std::tan(glm::radians(42.0f));
    s.cell = 4 * kR;
    s.rest_speed = 0.3f;
    s.height = height;
    s.pocket_reach = pocket;
    return s;
}

size_t check_projection(const Frame& f, std::vector<glm::vec3> x, const char* what, AvalancheSettings::Height height,
                        float pocket = 0) {
    SCOPED_TRACE(std::string(what) + (height == AvalancheSettings::Height::mass ? ", mass" : ", surface") + " heights, pocket " + std::to_string(pocket) + ", up " + std::to_string(f.up.x) + " " + std::to_string(f.up.y) + " " +
                 std::to_string(f.up.z) + ", origin " + std::to_string(f.origin.x));
    const PlaneSdf ground(f.up, glm::dot(f.up, f.origin));
    const std::vector<float> r(x.size(), kR);
    const std::vector<glm::vec3> v(x.size(), glm::vec3(0.0f));
    const AvalancheSettings s = lattice_settings(height, pocket);
    // One grain's share of a column's height at the projection's packing
    // (0.6): the rounding of its stop rule, over the shortest distance.
    const float share = 4.18879f * kR * kR * kR / (0.6f * s.cell * s.cell);
    // Rounded positions: a grain's height along up is off by up to half an
    // ulp, so a step between two columns by up to one ulp, a slope over the
    // shortest distance by ulp / cell.
    const float ulp = ulp_at(f);
    const float bound = s.tan_angle + share / s.cell + ulp / s.cell;
    const float before = steepest_surface_slope(x, r, v, &ground, f.up, s);
    if (!(before > 2 * bound)) {
        ADD_FAILURE() << "the test pile is not over-steep: " << before;
        return 0;
    }
    const size_t n = x.size();
    const AvalancheResult out = avalanche_surface(x, r, v, &ground, f.up, s);
    EXPECT_TRUE(out.converged) << out.passes << " passes";
    EXPECT_GT(out.moved, 0u);
    if (x.size() != n) {
        ADD_FAILURE() << "grains " << n << " -> " << x.size();
        return 0;
    }
    const float after = steepest_surface_slope(x, r, v, &ground, f.up, s);
    EXPECT_LE(after, bound * 1.001f) << "steepest column slope " << glm::degrees(std::atan(after)) << " deg, bound "
                                     << glm::degrees(std::atan(bound)) << " deg";
    // Placed grains touch what they land on and overlap nothing: within a
    // hundredth of a radius, plus the rounding of two positions (each
    // coordinate by half an ulp: their distance by up to √3 ulp).
    float worst = 0;
    std::string where;
    for (size_t i = 0; i < n; ++i) {
        if (kR - ground.distance(x[i]) > worst)
            worst = kR - ground.distance(x[i]), where = "grain " + std::to_string(i) + " and the ground";
        for (size_t j = i + 1; j < n; ++j)
            if (2 * kR - glm::length(x[i] - x[j]) > worst)
                worst = 2 * kR - glm::length(x[i] - x[j]),
                where = "grains " + std::to_string(i) + " and " + std::to_string(j) + " (" +
                        std::to_string(glm::dot(x[i], f.up)) + ", " + std::to_string(glm::dot(x[j], f.up)) + " m up)";
    }
    EXPECT_LT(worst, 0.01f * kR + std::sqrt(3.0f) * ulp) << "deepest overlap " << worst << " m, " << where << "; " << out.moved << " moved";
    const size_t loose = loosely_held(f, x, out.moved_ids, 0.02f * kR + std::sqrt(3.0f) * ulp);
    std::printf("%s, pocket %.3f m, origin %.0f: %zu of %zu moved grains on fewer than three supports\n", what, pocket,
                double(f.origin.x), loose, out.moved_ids.size());
    return loose;
}

TEST(SurfaceAvalanche, ProjectsOverSteepPilesToTheAngleInAnyFrame) {
    const Frame frames[4] = {{glm::vec3(0.0f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(100.0f, -3.0f, 57.0f), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)},
                             {glm::vec3(1e4f, 0.0f, -1e4f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(-37.0f, 1e4f, 1e4f), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}};
    for (const auto height : {AvalancheSettings::Height::mass, AvalancheSettings::Height::surface})
        for (const Frame& f : frames) {
            const float R = 8 * kR;
            // A column of height 2 R (the requirement's collapsing column).
            check_projection(f, lattice(f, 16, R, [&](float) { return R; }), "column", height);
            // An 80° cone of base radius R.
            const float t = std::tan(glm::radians(80.0f));
            check_projection(f, lattice(f, 40, R, [&](float h) { return R - h / t; }), "cone 80", height);
        }
}

// With the pocket search (pocket_reach a radius, the solver's setting) the
// guarantee holds as before, and the moved grains pack: fewer rest on one
// or two grains than where they first touch.
TEST(SurfaceAvalanche, MovedGrainsRollIntoPocketsWithTheGuaranteeKept) {
    const Frame frames[4] = {{glm::vec3(0.0f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(100.0f, -3.0f, 57.0f), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)},
                             {glm::vec3(1e4f, 0.0f, -1e4f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(-37.0f, 1e4f, 1e4f), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}};
    const auto surface = AvalancheSettings::Height::surface;
    for (const Frame& f : frames) {
        const float R = 8 * kR, t = std::tan(glm::radians(80.0f));
        const auto column = lattice(f, 16, R, [&](float) { return R; });
        const auto cone = lattice(f, 40, R, [&](float h) { return R - h / t; });
        const size_t first_column = check_projection(f, column, "column", surface);
        const size_t pocket_column = check_projection(f, column, "column", surface, kR);
        const size_t first_cone = check_projection(f, cone, "cone 80", surface);
        const size_t pocket_cone = check_projection(f, cone, "cone 80", surface, kR);
        EXPECT_LT(pocket_column, first_column);
        EXPECT_LT(pocket_cone, first_cone);
    }
}

// The pocket search keeps a moved grain inside the column the stop rule
// chose (surface_avalanche.h, roll_into_pocket): a roll across into a
// neighbour, mostly a lower one on a slope, carried material past the
// column that takes it and left the projected flank under the angle
// (docs/grains-projection.md: 37 % of a packed column's pocketed grains
// crossed). Every move, pocket on and off, in every frame: the spot a grain
// was dropped at lies inside its chosen column across up (within half a
// cell of its centre along both across-up axes, plus the rounding of the
// two positions). Fails on the search without the column check (stop 44's):
// then hundreds of moves per pile end in a neighbour.
TEST(SurfaceAvalanche, PocketedGrainsRestInTheColumnTheStopRuleChose) {
    const Frame frames[4] = {{glm::vec3(0.0f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(100.0f, -3.0f, 57.0f), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)},
                             {glm::vec3(1e4f, 0.0f, -1e4f), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0)},
                             {glm::vec3(-37.0f, 1e4f, 1e4f), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}};
    for (const Frame& f : frames)
        for (const float pocket : {0.0f, kR}) {
            const float R = 8 * kR, t = std::tan(glm::radians(80.0f));
            for (int shape = 0; shape < 2; ++shape) {
                std::vector<glm::vec3> x = shape == 0 ? lattice(f, 16, R, [&](float) { return R; })
                                                      : lattice(f, 40, R, [&](float h) { return R - h / t; });
                const PlaneSdf ground(f.up, glm::dot(f.up, f.origin));
                const std::vector<float> r(x.size(), kR);
                const std::vector<glm::vec3> v(x.size(), glm::vec3(0.0f));
                AvalancheSettings s = lattice_settings(AvalancheSettings::Height::surface, pocket);
                s.baseline = 3;
                const AvalancheResult out = avalanche_surface(x, r, v, &ground, f.up, s);
                const float tol = 2 * ulp_at(f);
                size_t outside = 0;
                for (const AvalancheMove& m : out.moves) {
                    const glm::vec3 d = m.dropped - m.column;
                    outside += std::abs(glm::dot(d, f.e1)) > 0.5f * s.cell + tol ||
                               std::abs(glm::dot(d, f.e2)) > 0.5f * s.cell + tol;
                }
                std::printf("%s, pocket %.3f m, up %.0f %.0f %.0f, origin %.0f: %zu of %zu moves ended outside their column\n",
                            shape == 0 ? "column" : "cone 80", double(pocket), double(f.up.x), double(f.up.y),
                            double(f.up.z), double(f.origin.x), outside, out.moves.size());
                EXPECT_EQ(out.moves.size(), out.moved);
                EXPECT_GT(out.moved, 0u);
                EXPECT_EQ(outside, 0u) << (shape == 0 ? "column" : "cone 80") << ", pocket " << pocket << ", up "
                                       << f.up.x << " " << f.up.y << " " << f.up.z << ", origin " << f.origin.x;
            }
        }
}

}  // namespace
