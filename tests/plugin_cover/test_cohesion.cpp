// Cohesion (cohesion.cpp, docs/cover.md): the smoothing does not shrink a
// smooth host's cap, conserves mass, and layers too thin to hide the host
// gather into patches.
#include "cover_scenes.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

constexpr double kDepth = 0.1, kSpacing = 0.02;

CoverSettings cohesion_settings(double cohesion) {
    CoverSettings s;
    s.depth = kDepth;
    s.spread_deg = 0;
    s.rays = 1;
    s.stability = false;  // only cohesion acts
    s.sample_spacing = kSpacing;
    s.cohesion = cohesion;
    s.patch_thickness = 0;
    return s;
}

}  // namespace

// A smooth host is not shrunk: on a large sphere cap (curvature radius 20 x
// the depth) the thickness at the top stays the deposit's.
TEST(CoverCohesion, ASmoothCapKeepsItsDepth) {
    InputMesh m = plane(2, 100);
    const double R = 20 * kDepth;
    for (auto& p : m.positions) p.y = float(std::sqrt(R * R - p.x * p.x - p.z * p.z) - R);
    m = finish(std::move(m), "cap", 1);
    const auto cov = compute_coverage({m}, cohesion_settings(1.0), nullptr);
    const auto& c = cov.surfaces.at(0);
    for (size_t v = 0; v < c.positions.size(); ++v)
        if (std::hypot(c.positions[v].x, c.positions[v].z) < 0.3f) {
            EXPECT_NEAR(c.thickness[v], c.deposit[v], 0.02 * kDepth) << c.positions[v].x << " " << c.positions[v].z;
        }
}

// A layer thinner than patch_thickness (a steep face's film: 0.1 m of fall on
// faces at 86 and 88 degrees, 7 and 3.5 mm slope-normal) gathers into patches
// of about that thickness covering about the film's share of the area; mass
// exact. The share's spread: the score is coherent over about the depth, so
// a 2 m face holds ~400 independent cells, sd sqrt(f (1 - f) / 400) < 0.03;
// the soft edges widen it a little more.
TEST(CoverCohesion, AThinFilmGathersIntoPatches) {
    for (double deg : {86.0, 88.0}) {
        SCOPED_TRACE("tilt " + std::to_string(deg));
        CoverSettings s = cohesion_settings(0);
        s.patch_thickness = 0.01;
        s.seed = 3;
        const auto cov = compute_coverage({tilted_plane(2, 20, deg)}, s, nullptr);
        const auto& c = cov.surfaces.at(0);
        EXPECT_NEAR(plugin::cover::surface_mass(c, c.thickness, s.density), cov.mass_deposited_kg,
                    1e-9 * cov.mass_deposited_kg);
        double covered = 0, total = 0, film = 0;
        for (size_t v = 0; v < c.positions.size(); ++v) {
            total += c.area[v], film += c.deposit[v] * c.area[v];
            if (c.thickness[v] > 0.5 * s.patch_thickness) covered += c.area[v];
        }
        film /= total;
        ASSERT_LT(film, s.patch_thickness);
        EXPECT_NEAR(covered / total, film / s.patch_thickness, 0.12);
        // Patches or bare: few samples keep a film well below the patch thickness.
        double between = 0;
        for (size_t v = 0; v < c.positions.size(); ++v)
            if (c.thickness[v] > 0.05 * s.patch_thickness && c.thickness[v] < 0.5 * s.patch_thickness) between += c.area[v];
        EXPECT_LT(between / total, 0.25);
    }
}
