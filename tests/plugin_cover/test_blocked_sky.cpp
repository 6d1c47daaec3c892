// No snow comes to rest under a blocked sky (settle.cpp, issue 25 part 1):
// snow that slides or falls moves down and never comes to rest on an
// upward-facing surface whose whole fall cone is blocked (exposure 0),
// unless it fell there from directly above. The measure: the mass on
// upward-facing samples (support y >= 0.05) with exposure 0 farther than one
// sample spacing from every open sample (the drip line, which the samples
// resolve to a spacing). It is zero: snow falling off an edge from directly
// above lands within half a spacing of the edge and stays where it lands.
//
// The cases: the overhang shapes of overhang_scenes.h (mushroom, roofed
// table, coil) and a table top under a roof with a barred skylight (whose
// open patches fill up to the bar above them), covered with default
// settings at the origin and at 1e4 m and at several yaws; and snow sliding
// down a steep ramp in under a roof (it used to be buried on the ramp's last
// patch under the roof, "the way down leads in under a shelter"). Each keeps
// deposited = retained + landed + left to 1e-9.
#include "scene_dragon.h"
#include "cover_scenes.h"
#include "overhang_scenes.h"
#include "blocked_sky_measure.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <unordered_map>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::Coverage;
using plugin::cover::CoverSettings;
using plugin::cover::CoveredSurface;
using plugin::cover::compute_coverage;

namespace {

constexpr double kDeg = snowfx::common::kPi / 180.0;

// The places and turns every case is run at: the code must not care where a
// scene stands or which way it faces about the vertical.
const glm::vec3 kPlaces[] = {glm::vec3(0), glm::vec3(1.0e4f, 37.25f, -1.0e4f)};
const double kYawsDeg[] = {0.0, 37.0, 123.0, 250.0};

// Turns a scene by `yaw` (radians) about the vertical through its origin,
// then moves it to `at`.
void place(std::vector<InputMesh>& scene, glm::vec3 at, double yaw) {
    const float c = float(std::cos(yaw)), sn = float(std::sin(yaw));
    for (auto& m : scene) {
        for (auto& p : m.positions) p = glm::vec3(c * p.x - sn * p.z, p.y, sn * p.x + c * p.z) + at;
        m.normals = plugin::core::vertex_normals(m.positions, m.indices);
    }
}

std::string describe(const UnderBlockedSky& u) {
    char b[160];
    std::snprintf(b, sizeof b, "%zu of %zu samples under a blocked sky beyond the drip line hold %.3g kg", u.snowy,
                  u.samples, u.kg);
    std::string out = b;
    for (int open = 1; open >= 0; --open)
        for (size_t r = 0; r < plugin::cover::kSnowRoutes; ++r)
            if (u.by_route[open][r] > 0) {
                std::snprintf(b, sizeof b, "; %.3g kg %s (straight up %s)", u.by_route[open][r],
                              plugin::cover::route_name(plugin::cover::SnowRoute(r)), open ? "open" : "blocked");
                out += b;
            }
    if (u.unrouted > 0) std::snprintf(b, sizeof b, "; %.3g kg with no route", u.unrouted), out += b;
    return out;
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

// The overhang shapes (overhang_scenes.h), default settings: after
// stability no sample under a fully blocked fall cone beyond the drip line
// holds snow, at the origin and at 1e4 m, at four yaws.
TEST(CoverBlockedSky, NoSnowUnderTheOverhangShapesAnywhereAtAnyYaw) {
    for (glm::vec3 at : kPlaces)
        for (double yaw : kYawsDeg)
            for (const Shape& shape : overhang_shapes(at, yaw * kDeg)) {
                const std::string where = std::string(shape.name) + ", yaw " + std::to_string(int(yaw)) +
                                          (at.x != 0 ? ", at 1e4 m" : ", at the origin");
                SCOPED_TRACE(where);
                const CoverSettings s = fall_settings();
                const Coverage cov = compute_coverage(shape.meshes, s, nullptr);
                EXPECT_LT(balance_error(cov), 1e-9);
                const UnderBlockedSky u = under_blocked_sky(cov.surfaces, cov.sample_spacing, s.density);
                std::printf("[ figures  ] %s: %s; balance error %.2g\n", where.c_str(), describe(u).c_str(), balance_error(cov));
                EXPECT_GT(u.samples, 20u) << "the shape shelters something";
                EXPECT_EQ(u.snowy, 0u) << describe(u);
            }
}

// A full holding patch: the table's samples under the skylight's edges
// (and the bar's) see the sky but have the roof 5 cm above them. Loose snow put on
// every skylit sample (20 cm of it) fills them to the roof; what they cannot
// hold must not fall through the table onto the sheltered ground under it,
// nor spread onto the sheltered table top under the roof.
TEST(CoverBlockedSky, AFullPatchUnderASkylightSendsNoSnowUnderTheRoof) {
    for (glm::vec3 at : kPlaces)
        for (double yaw : kYawsDeg) {
            const std::string where = "yaw " + std::to_string(int(yaw)) + (at.x != 0 ? ", at 1e4 m" : ", at the origin");
            SCOPED_TRACE(where);
            const CoverSettings s = fall_settings();
            std::vector<InputMesh> scene = skylit_table();
            place(scene, at, yaw * kDeg);
            Prepared pr;
            prepare(scene, s, pr);
            std::vector<std::vector<double>> loose(pr.surfaces.size());
            double added = 0;
            size_t skylit = 0;
            for (size_t si = 0; si < pr.surfaces.size(); ++si) {
                const auto& c = pr.surfaces[si];
                loose[si].assign(c.positions.size(), 0.0);
                for (size_t v = 0; v < c.positions.size(); ++v)
                    if (c.exposure[v] > 0 && c.support[v].y > 0.9f && std::abs(c.positions[v].y - at.y - 0.55f) < 1e-3f) {
                        loose[si][v] = 0.2 * c.area[v] * s.density;
                        added += loose[si][v], ++skylit;
                    }
            }
            ASSERT_GT(skylit, 10u) << "the skylight lets the sky onto the table";
            const UnderBlockedSky before = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
            ASSERT_GT(before.samples, 100u) << "the roof and the table shelter something";
            const double m0 = total_mass(pr.surfaces, s.density);
            const auto settled = plugin::cover::settle_loose_snow(pr.surfaces, pr.rays, s, pr.spacing, 1.0, loose, nullptr);
            EXPECT_NEAR(total_mass(pr.surfaces, s.density) + settled.left_kg, m0 + added, 1e-9 * (m0 + added));
            // The open samples under the roof's and the bar's edges fill up to the
            // roof, 5 cm above them, and what they cannot hold has no place
            // on the targets: some of it leaves (the case is a full patch).
            EXPECT_GT(settled.left_kg, 0.0) << "the skylit patches under the roof's edges fill up and overflow";
            const UnderBlockedSky u = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
            std::printf("[ figures  ] skylit table, %s: %s; %.3g kg added, %.3g kg left\n", where.c_str(), describe(u).c_str(),
                        added, settled.left_kg);
            EXPECT_EQ(u.kg, 0.0) << describe(u);
        }
}

// Defect B. A 60-degree ramp runs down in under an opaque roof onto a floor
// (one mesh). Snow put on the ramp's open upper part slides down; under the
// roof it must not be buried on the ramp's lowest patch (it slid there, it
// did not fall from above), nor rest on the sheltered floor: it goes on down,
// here over the floor's free edge beyond the roof, or out of the scene.
TEST(CoverBlockedSky, SnowSlidInUnderAShelterIsNotBuriedThere) {
    for (glm::vec3 at : kPlaces)
    for (double yaw : {0.0, 123.0}) {
        SCOPED_TRACE("yaw " + std::to_string(int(yaw)) + (at.x != 0 ? ", at 1e4 m" : ""));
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
        place(scene, at, yaw * kDeg);
        Prepared pr;
        prepare(scene, s, pr);
        ASSERT_EQ(pr.surfaces.size(), 1u);
        auto& r = pr.surfaces[0];
        std::vector<std::vector<double>> loose(1, std::vector<double>(r.positions.size(), 0.0));
        double added = 0;
        for (size_t v = 0; v < r.positions.size(); ++v)
            if (r.exposure[v] > 0 && r.support[v].y < 0.9f && r.positions[v].y - at.y > 0.35f) loose[0][v] = 0.01, added += 0.01;
        ASSERT_GT(added, 0.0) << "the ramp's upper part is open";
        const UnderBlockedSky before = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
        ASSERT_GT(before.samples, 50u) << "the ramp's foot and the floor are sheltered";
        const double m0 = total_mass(pr.surfaces, s.density);
        // Scene scale 1 m, as compute_coverage takes it (the bounding box's diagonal).
        const auto settled = plugin::cover::settle_loose_snow(pr.surfaces, pr.rays, s, pr.spacing, 1.0, loose, nullptr);
        EXPECT_NEAR(total_mass(pr.surfaces, s.density) + settled.left_kg, m0 + added, 1e-9 * (m0 + added));
        const UnderBlockedSky u = under_blocked_sky(pr.surfaces, pr.spacing, s.density);
        EXPECT_EQ(u.kg, 0.0) << describe(u);
    }
}

// A fall does not pass through the host. The bell (overhang_scenes.h): snow
// sliding off its roof falls from the eave and meets the wall below, which
// leans out past the 87 degrees at which faces carry snow; the fall ray went
// on into the solid, out of the underside and onto the ground under the
// bell, where the fall cone and the sky straight up are blocked. Default
// settings, at the origin and at 1e4 m, four yaws: no snow there, the roof's
// snow lands on the ground outside, balance to 1e-9. (On main, 54efabd, the
// bell holds snow there in every case.)
TEST(CoverBlockedSky, AFallDoesNotPassThroughTheHost) {
    for (glm::vec3 at : kPlaces)
        for (double yaw : kYawsDeg) {
            const std::string where = "yaw " + std::to_string(int(yaw)) + (at.x != 0 ? ", at 1e4 m" : ", at the origin");
            SCOPED_TRACE(where);
            std::vector<InputMesh> scene = bell();
            place(scene, at, yaw * kDeg);
            const CoverSettings s = fall_settings();
            const Coverage cov = compute_coverage(scene, s, nullptr);
            EXPECT_LT(balance_error(cov), 1e-9);
            EXPECT_GT(cov.mass_landed_kg, 0.01 * cov.mass_deposited_kg) << "the roof sheds onto the ground";
            plugin::core::RayScene rays;
            plugin::cover::build_occluder_scene(rays, cov.surfaces, scene);
            const UnderBlockedSky u = under_blocked_sky(cov.surfaces, cov.sample_spacing, s.density, &rays, 1e-5 * 3.0);
            std::printf("[ figures  ] bell, %s: %s (%.3g kg against the rule); landed %.4g of %.4g kg, balance error %.2g\n",
                        where.c_str(), describe(u).c_str(), u.forbidden_kg, cov.mass_landed_kg, cov.mass_deposited_kg,
                        balance_error(cov));
            EXPECT_GT(u.samples, 100u) << "the bell shelters the ground under it";
            EXPECT_EQ(u.snowy, 0u) << describe(u);
        }
}

// The settler's vertical rays pass faces they graze (cover/clearance.h). A
// wall (one vertical sheet, 1 m by 1 m) stands 0.5 m over a ground, in the
// xy plane, in the yz plane and turned 37 degrees about the vertical, at
// the origin and at 1e4 m. From points in the wall's plane under its foot
// line the sky straight up is open (nothing but the sheet, edge-on, stands
// above them), and from points in its plane over its top the ray down meets
// the ground, not the sheet. A horizontal sheet (the xz plane) over the same
// points does cover them (the rule passes only grazed faces). Note: this
// Embree build does not report these edge-on hits (the test also passes
// with the rule taken out), so it checks the helper's answers, not the
// grazing case of issue 25 (a tilted table's walls), which no test here
// reproduces yet.
TEST(CoverBlockedSky, VerticalRaysPassAWallTheyGraze) {
    using plugin::cover::covered_above;
    using plugin::cover::vertical_ray;
    for (glm::vec3 at : kPlaces)
        for (double yaw_deg : {0.0, 90.0, 37.0}) {
            const std::string where = "wall at yaw " + std::to_string(int(yaw_deg)) + (at.x != 0 ? ", at 1e4 m" : ", at the origin");
            SCOPED_TRACE(where);
            const double yaw = yaw_deg * kDeg;
            const glm::dvec3 along(std::cos(yaw), 0, std::sin(yaw));  // the wall's horizontal direction
            auto world = [&](double a, double y) { return glm::vec3(glm::dvec3(at) + a * along + glm::dvec3(0, y, 0)); };
            InputMesh wall;
            wall.positions = {world(-0.5, 0.5), world(0.5, 0.5), world(-0.5, 1.5), world(0.5, 1.5)};
            wall.indices = {0, 1, 2, 1, 3, 2};
            wall = finish(wall, "wall", 2);
            wall.flags = SNOWFX_MESH_OCCLUDER;
            std::vector<InputMesh> ground = {plane(3, 6)};
            place(ground, at, 0.0);
            ground[0].flags = SNOWFX_MESH_OCCLUDER;
            plugin::core::RayScene rays;
            plugin::cover::build_occluder_scene(rays, {}, {ground[0], wall});
            size_t covered = 0, met_wall = 0, missed_ground = 0;
            const int n = 200;
            for (int k = 0; k < n; ++k) {
                const double a = -0.45 + 0.9 * k / (n - 1);
                covered += covered_above(rays, world(a, 0.5 - 0.3 * k / n));  // under the foot line, up to it
                const plugin::core::RayHit down = vertical_ray(rays, world(a, 1.5 + 0.3 * k / n), -1.0f);
                met_wall += down.hit && down.geometry == 1;
                missed_ground += !down.hit || down.geometry != 0 || std::abs(down.t - (1.5f + 0.3f * k / n)) > 1e-3f;
            }
            EXPECT_EQ(covered, 0u) << "points in the wall's plane under it counted as under cover";
            EXPECT_EQ(met_wall, 0u) << "rays down the wall's plane stopped on the wall";
            EXPECT_EQ(missed_ground, 0u);
            // A horizontal sheet over the same points covers them.
            InputMesh roof;
            roof.positions = {at + glm::vec3(-0.6f, 0.8f, -0.6f), at + glm::vec3(0.6f, 0.8f, -0.6f),
                              at + glm::vec3(-0.6f, 0.8f, 0.6f), at + glm::vec3(0.6f, 0.8f, 0.6f)};
            roof.indices = {0, 2, 1, 1, 2, 3};
            roof = finish(roof, "roof", 3);
            roof.flags = SNOWFX_MESH_OCCLUDER;
            plugin::core::RayScene roofed;
            plugin::cover::build_occluder_scene(roofed, {}, {ground[0], wall, roof});
            size_t open = 0;
            for (int k = 0; k < n; ++k) open += !covered_above(roofed, world(-0.45 + 0.9 * k / (n - 1), 0.5 - 0.3 * k / n));
            EXPECT_EQ(open, 0u) << "a horizontal sheet above does cover";
        }
}

// The dragon of scenes/dragon.json (the scan, its transform, the ground in
// the same generator, the scene's cover parameters, as
// bench_plugin_cover_settle): no snow against the rule under a blocked sky
// beyond a spacing of the drip line, balance to 1e-9. Needs assets/.
TEST(CoverBlockedSky, NoSnowAgainstTheRuleUnderTheDragon) {
    InputMesh dragon;
    std::string why;
    ASSERT_TRUE(scene_dragon(dragon, why)) << why;
    CoverSettings s;
    s.depth = 0.04, s.sample_spacing = 0.012, s.rays = 24, s.spread_deg = 8, s.far_spacing = 0.15;
    const std::vector<InputMesh> scene = {dragon, plane(14, 1, 0, "ground", 1)};
    const Coverage cov = compute_coverage(scene, s, nullptr);
    EXPECT_LT(balance_error(cov), 1e-9);
    plugin::core::RayScene rays;
    plugin::cover::build_occluder_scene(rays, cov.surfaces, scene);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& m : scene)
        for (const auto& q : m.positions) lo = glm::min(lo, glm::dvec3(q)), hi = glm::max(hi, glm::dvec3(q));
    const UnderBlockedSky u = under_blocked_sky(cov.surfaces, cov.sample_spacing, s.density, &rays, 1e-5 * glm::length(hi - lo));
    std::printf("[ figures  ] dragon: %s (%.3g kg against the rule, %.3g allowed)\n", describe(u).c_str(), u.forbidden_kg, u.allowed_kg);
    EXPECT_GT(u.samples, 1000u) << "the dragon shelters something";
    EXPECT_EQ(u.forbidden_kg, 0.0) << describe(u);
}
