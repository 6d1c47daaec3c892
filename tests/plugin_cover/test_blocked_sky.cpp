// No snow comes to rest under a blocked sky (settle.cpp, issue 25 part 1):
// snow that slides or falls moves down and never comes to rest on an
// upward-facing surface whose whole fall cone is blocked (exposure 0),
// unless it fell there from directly above. The measure: the mass on
// upward-facing samples (support y >= 0.05) with exposure 0 farther than one
// sample spacing from every open sample (the drip line, which the samples
// resolve to a spacing). It is zero: snow falling off an edge from directly
// above lands within half a spacing of the edge and stays where it lands.
//
// The case here: snow sliding down a steep ramp in under a roof (it used to
// be buried on the ramp's last patch under the roof, "the way down leads in
// under a shelter"), at two yaws, with deposited = retained + left to 1e-9.
// (The overhang shapes: CoverFall.NoSnowUnderABlockedFallCone, test_fall.cpp.)
#include "cover_scenes.h"
#include "overhang_scenes.h"
#include "blocked_sky_measure.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <unordered_map>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::Coverage;
using plugin::cover::CoverSettings;
using plugin::cover::CoveredSurface;
using plugin::cover::compute_coverage;

namespace {

std::string describe(const UnderBlockedSky& u) {
    char b[160];
    std::snprintf(b, sizeof b, "%zu of %zu samples under a blocked sky beyond the drip line hold %.3g kg", u.snowy,
                  u.samples, u.kg);
    return b;
}

// The surfaces of `scene` with their exposure (occlusion), before any
// settling: thickness = deposit. The settling tests below put loose snow on
// chosen samples and settle it (settle_loose_snow) against the same rays.
struct Prepared {
    std::vector<CoveredSurface> surfaces;
    plugin::core::RayScene rays;
    double spacing = 0;
};
void prepare(const std::vector<InputMesh>& scene, const CoverSettings& s, Prepared& out) {
    CoverSettings off = s;
    off.stability = false;
    off.cohesion = 0;
    off.patch_thickness = 0;
    Coverage cov = compute_coverage(scene, off, nullptr);
    out.surfaces = std::move(cov.surfaces);
    out.spacing = cov.sample_spacing;
    plugin::cover::build_occluder_scene(out.rays, out.surfaces, scene);
}

double total_mass(const std::vector<CoveredSurface>& surfaces, double density) {
    double m = 0;
    for (const auto& c : surfaces) m += plugin::cover::surface_mass(c, c.thickness, density);
    return m;
}

}  // namespace

// Defect B. A 60-degree ramp runs down in under an opaque roof onto a floor
// (one mesh). Snow put on the ramp's open upper part slides down; under the
// roof it must not be buried on the ramp's lowest patch (it slid there, it
// did not fall from above), nor rest on the sheltered floor: it goes on down,
// here over the floor's free edge beyond the roof, or out of the scene.
TEST(CoverBlockedSky, SnowSlidInUnderAShelterIsNotBuriedThere) {
    for (double yaw : {0.0, 123.0}) {
        SCOPED_TRACE("yaw " + std::to_string(int(yaw)));
        CoverSettings s = fall_settings();
        s.sample_spacing = 0.02;
        // Profile in x: ramp from (-0.4, 0.4) down to (0, 0) at 45 deg... 60 deg, then a flat floor to x = 0.5.
        const double t = std::tan(60 * snowfx::common::kPi / 180.0), run = 0.25;
        InputMesh m;
        const int nz = 10;
        const double xs[3] = {-run, 0.0, 0.5};
        for (int j = 0; j <= nz; ++j)
            for (double x : xs) m.positions.push_back({float(x), float(x < 0 ? -x * t : 0.0), float(-0.25 + 0.5 * j / nz)});
        for (int j = 0; j < nz; ++j)
            for (uint32_t i = 0; i < 2; ++i) {
                const uint32_t a = j * 3 + i, b = a + 1, c = a + 3, d = c + 1;
                m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
            }
        m = finish(m, "ramp", 1);
        InputMesh roof = box({-0.12f, 0.3f, -0.6f}, {0.8f, 0.32f, 0.6f}, "roof", 2);
        roof.flags = SNOWFX_MESH_OCCLUDER;
        std::vector<InputMesh> scene = {m, roof};
        const float c = float(std::cos(yaw * snowfx::common::kPi / 180)), sn = float(std::sin(yaw * snowfx::common::kPi / 180));
        for (auto& mm : scene) {
            for (auto& p : mm.positions) p = glm::vec3(c * p.x - sn * p.z, p.y, sn * p.x + c * p.z);
            mm.normals = plugin::core::vertex_normals(mm.positions, mm.indices);
        }
        Prepared pr;
        prepare(scene, s, pr);
        ASSERT_EQ(pr.surfaces.size(), 1u);
        auto& r = pr.surfaces[0];
        std::vector<std::vector<double>> loose(1, std::vector<double>(r.positions.size(), 0.0));
        double added = 0;
        for (size_t v = 0; v < r.positions.size(); ++v)
            if (r.exposure[v] > 0 && r.support[v].y < 0.9f && r.positions[v].y > 0.35f) loose[0][v] = 0.01, added += 0.01;
        ASSERT_GT(added, 0.0) << "the ramp's upper part is open";
        const UnderBlockedSky before = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
        ASSERT_GT(before.samples, 50u) << "the ramp's foot and the floor are sheltered";
        const double m0 = total_mass(pr.surfaces, s.density);
        const auto settled = plugin::cover::settle_loose_snow(pr.surfaces, pr.rays, s, pr.spacing, 1.0, loose, nullptr);
        EXPECT_NEAR(total_mass(pr.surfaces, s.density) + settled.left_kg, m0 + added, 1e-9 * (m0 + added));
        const UnderBlockedSky u = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
        EXPECT_EQ(u.kg, 0.0) << describe(u);
    }
}
