// Flake meshes: watertight, consistently oriented outward, within budget, of
// physical size, and following the lattice contour.
#include "abi/generator.h"
#include "flakes/flake_mesh.h"
#include "flakes/planar_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace snowfx::plugin::flakes;

namespace {

GrowthParams params(double alpha, double beta, double gamma, int radius) {
    GrowthParams p;
    p.alpha = alpha; p.beta = beta; p.gamma = gamma; p.radius = radius;
    return p;
}

// Every directed edge once and its reverse once: each undirected edge is in
// exactly two triangles with opposite directions (closed, oriented surface).
void expect_watertight(const FlakeMesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < m.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) ++directed[{m.indices[t + k], m.indices[t + (k + 1) % 3]}];
    int64_t bad = 0;
    for (auto& [e, n] : directed) {
        auto rev = directed.find({e.second, e.first});
        if (n != 1 || rev == directed.end() || rev->second != 1) ++bad;
    }
    EXPECT_EQ(bad, 0) << "edges not shared by exactly two oppositely oriented triangles";
    // Outward orientation: the signed volume is positive.
    double volume = 0;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::dvec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    EXPECT_GT(volume, 0.0);
}

double max_radius_xy(const FlakeMesh& m) {
    double r = 0;
    for (auto& p : m.positions) r = std::max(r, double(std::hypot(p.x, p.y)));
    return r;
}

}  // namespace

TEST(FlakeMesh, ContourOfHexPlateIsItsHexagon) {
    // β = 0, γ = 1 for 6 steps: a hexagonal ball of radius 6 cells; the
    // contour lies between the ice ring (distance 6) and the next ring.
    GrowthParams p = params(1.0, 0.0, 1.0, 20);
    p.max_steps = 6;
    FlakeField f = grow_flake(p);
    PlanarMesh m = contour_ice(FlakeRaster(f));
    double area = 0;
    for (auto& t : m.triangles) {
        const glm::dvec2 a = m.xy[t[0]], b = m.xy[t[1]], c = m.xy[t[2]];
        const double cr = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        EXPECT_GT(cr, 0.0);
        area += 0.5 * cr;
    }
    // Hexagon through the ring-6 centres has area (3√3/2)·6²; the contour sits
    // 10 %..90 % of the way to ring 7 (clamped interpolation), so the area lies
    // between the hexagons of "radius" 6.1 and 6.9.
    const double k = 1.5 * std::sqrt(3.0);
    EXPECT_GT(area, k * 6.1 * 6.1);
    EXPECT_LT(area, k * 6.9 * 6.9);
}

TEST(FlakeMesh, WatertightWithinBudgetAndOfPhysicalSize) {
    struct Case { double alpha, beta, gamma; int radius; int64_t budget; };
    for (const Case& c : {Case{1.0, 0.4, 0.001, 60, 4000}, Case{1.0, 0.6, 0.01, 60, 2000},
                          Case{1.0, 0.95, 0.0, 50, 3000}, Case{1.0, 0.35, 0.001, 80, 10000},
                          Case{1.0, 0.4, 0.001, 200, 4000} /* the snowfx flake default */}) {
        FlakeField f = grow_flake(params(c.alpha, c.beta, c.gamma, c.radius));
        FlakeMeshParams mp;
        mp.triangle_budget = c.budget;
        FlakeMesh m = mesh_flake(f, mp);
        SCOPED_TRACE("beta " + std::to_string(c.beta));
        EXPECT_GT(m.contour_triangles, c.budget) << "the case should need simplification";
        EXPECT_LE(int64_t(m.triangle_count()), c.budget);
        // Simplification uses most of the budget (it stops as soon as it fits).
        EXPECT_GT(int64_t(m.triangle_count()), c.budget * 8 / 10);
        expect_watertight(m);
        EXPECT_NEAR(max_radius_xy(m), 0.5 * mp.diameter, 0.02 * mp.diameter);
        double zmax = 0;
        for (auto& p : m.positions) zmax = std::max(zmax, double(std::abs(p.z)));
        // Thickest point: the full nominal thickness diameter/aspect (relief 1 at most).
        EXPECT_LE(2 * zmax, mp.diameter / mp.aspect * 1.0001);
        EXPECT_GT(2 * zmax, 0.5 * mp.diameter / mp.aspect);
    }
}

TEST(FlakeMesh, UnsimplifiedContourIsWatertight) {
    FlakeField f = grow_flake(params(1.0, 0.4, 0.001, 40));
    FlakeMeshParams mp;
    mp.triangle_budget = 1 << 30;
    FlakeMesh m = mesh_flake(f, mp);
    EXPECT_EQ(int64_t(m.triangle_count()), m.contour_triangles);
    expect_watertight(m);
}

TEST(FlakeMesh, RidgeIsHigherInsideArmsThanAtOutline) {
    FlakeField f = grow_flake(params(1.0, 0.0, 0.25, 30));  // γ > 0: the age map
    FlakeRaster r(f);
    EXPECT_FLOAT_EQ(r.relief(0, 0), 1.0f);  // oldest and deepest
    // Relief decreases outward along an axis, strictly from centre to rim.
    float prev = 2.0f;
    for (int q = 0; q <= 30 && r.ice(q, 0); ++q) {
        EXPECT_LT(r.relief(q, 0), prev);
        prev = r.relief(q, 0);
    }
    EXPECT_THROW(parse_relief_source("bumpy"), snowfx::plugin::InvalidArgument);
}

TEST(FlakeMesh, RejectsBadParameters) {
    FlakeField f = grow_flake(params(1.0, 0.0, 1.0, 5));
    FlakeMeshParams mp;
    mp.diameter = -1;
    EXPECT_THROW(mesh_flake(f, mp), snowfx::plugin::InvalidArgument);
    mp = {};
    mp.triangle_budget = 10;
    EXPECT_THROW(mesh_flake(f, mp), snowfx::plugin::InvalidArgument);
}
