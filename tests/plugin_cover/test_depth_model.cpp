// The depth model: flat-plane depth and volume, the cos(theta) law on tilted
// planes, repose stability and its mass bookkeeping (docs/cover.md checks 1-3, 7).
#include "cover/cover_mesh.h"
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {
CoverSettings settings(double depth = 0.1, double spread = 0, bool stability = false) {
    CoverSettings s;
    s.depth = depth;
    s.spread_deg = spread;
    s.stability = stability;
    s.rays = 32;
    s.sample_spacing = 0.25;
    return s;
}
auto all = [](const glm::vec3&) { return true; };
}  // namespace

TEST(CoverDepth, FlatPlaneGetsDepthAndVolume) {
    for (double spread : {0.0, 15.0}) {
        SCOPED_TRACE(spread);
        std::vector<InputMesh> scene = {plane(4, 4)};
        auto cov = compute_coverage(scene, settings(0.1, spread, true), nullptr);
        ASSERT_EQ(cov.surfaces.size(), 1u);
        const auto& c = cov.surfaces[0];
        EXPECT_NEAR(mean_over(c, c.thickness, all), 0.1, 0.001);
        auto mesh = plugin::cover::closed_cover_mesh(c, 1e-6);
        auto report = plugin::core::check_closed_mesh(mesh.positions, mesh.indices);
        EXPECT_NEAR(report.volume, 0.1 * 16.0, 0.01 * 0.1 * 16.0) << "volume = h0 * area within 1 %";
        EXPECT_NEAR(cov.mass_on_targets_kg(), 100 * 0.1 * 16.0, 0.01 * 160);
        EXPECT_NEAR(cov.horizontal_area_m2, 16.0, 1e-3);
        // Every snow_depth value is the local thickness: h0 everywhere on an open plane.
        for (float d : mesh.attributes[0].data) EXPECT_NEAR(d, 0.1, 1e-3);
    }
}

TEST(CoverDepth, TiltedPlanesFollowTheCosineLawWithoutStability) {
    for (double deg : {0.0, 20.0, 35.0, 50.0, 65.0, 80.0})
        for (double spread : {0.0, 8.0}) {
            SCOPED_TRACE("tilt " + std::to_string(deg) + " spread " + std::to_string(spread));
            std::vector<InputMesh> scene = {tilted_plane(2, 2, deg)};
            auto cov = compute_coverage(scene, settings(0.1, spread, false), nullptr);
            const auto& c = cov.surfaces[0];
            const double expect = 0.1 * std::cos(deg * snowfx::common::kPi / 180.0);
            // Zero cone: exact. A symmetric cone: E[n.d] = cos(theta) E[a.d] (theta + spread < 90);
            // tolerance from the stratified estimate's spread over samples (measured < 0.5 %).
            EXPECT_NEAR(mean_over(c, c.thickness, all), expect, spread == 0 ? 1e-6 : 0.01 * 0.1);
            // Vertical depth (thickness / cos) stays h0: mass per horizontal area is constant.
            EXPECT_NEAR(cov.mass_on_targets_kg() / cov.horizontal_area_m2, 100 * 0.1, spread == 0 ? 1e-4 : 0.15);
        }
}

TEST(CoverDepth, RetentionFallsPastTheReposeAngle) {
    for (const char* type : {"fluffy", "coarse"}) {
        SCOPED_TRACE(type);
        const double repose = plugin::cover::repose_preset(type);
        double previous = 2;
        for (double deg = 0; deg <= 85; deg += 5) {
            std::vector<InputMesh> scene = {tilted_plane(2, 2, deg)};
            CoverSettings s = settings(0.1, 0, true);
            s.repose_deg = repose;
            s.dusting = 0.1;
            auto cov = compute_coverage(scene, s, nullptr);
            const double retained = cov.mass_on_targets_kg() / cov.mass_deposited_kg;
            // (Away from the two break angles, where float normals decide either way.)
            if (deg < repose - 5.5) {
                EXPECT_NEAR(retained, 1.0, 1e-9) << deg;
            }
            if (deg > repose + 0.5) {
                EXPECT_NEAR(retained, 0.1, 1e-9) << deg << ": the dusting floor";
            }
            EXPECT_LE(retained, previous + 1e-12) << "monotone in the tilt";
            previous = retained;
            // Nothing below catches what slides off an isolated slope: it is lost, and accounted for.
            EXPECT_NEAR(cov.mass_on_targets_kg() + cov.mass_left_kg, cov.mass_deposited_kg, 1e-6 * cov.mass_deposited_kg);
        }
    }
}

TEST(CoverDepth, StabilityConservesMassAndDropsRoofSnowOnTheGround) {
    // A 60-degree shed roof (x in [-0.3, 0.3], rising toward +x, 0.5 to 1.5 m high) over the ground.
    InputMesh roof = tilted_plane(1.2f, 4, 60.0);
    for (auto& p : roof.positions) p.y += 1.0f;
    roof = finish(roof, "roof", 2);
    std::vector<InputMesh> scene = {plane(6, 6), roof};
    CoverSettings s = settings(0.1, 5, true);
    s.sample_spacing = 0.05;
    s.cohesion = 0;  // the settled pile itself (cohesion smooths it afterwards: test_cohesion.cpp)
    auto cov = compute_coverage(scene, s, nullptr);
    ASSERT_EQ(cov.surfaces.size(), 2u);
    EXPECT_NEAR(cov.mass_on_targets_kg() + cov.mass_left_kg, cov.mass_deposited_kg, 1e-6 * cov.mass_deposited_kg);
    EXPECT_LT(cov.mass_left_kg, 1e-9) << "all roof snow lands on the ground";
    const auto& ground = cov.surfaces[0];
    const auto& roof_c = cov.surfaces[1];
    double roof_deposit = plugin::cover::surface_mass(roof_c, roof_c.deposit, s.density);
    double roof_final = plugin::cover::surface_mass(roof_c, roof_c.thickness, s.density);
    double ground_deposit = plugin::cover::surface_mass(ground, ground.deposit, s.density);
    double ground_final = plugin::cover::surface_mass(ground, ground.thickness, s.density);
    EXPECT_NEAR(roof_final, 0.1 * roof_deposit, 1e-6 * roof_deposit) << "60 deg > repose: dusting only";
    EXPECT_NEAR(ground_final - ground_deposit, roof_deposit - roof_final, 1e-6 * roof_deposit);
    // It lands beyond the low eave (x < -0.3), not under the roof (beyond the 5-degree
    // penumbra: up to 0.13 m wide under the high eave), and rests there as a pile at
    // the repose slope s against the roof's shadow: its toe is within h / s of the
    // eave, h = sqrt(2 s V), V the slid volume per metre of eave (test_repose.cpp).
    const double slope = std::tan(s.repose_deg * snowfx::common::kPi / 180.0);
    const double V = (roof_deposit - roof_final) / s.density / 1.2;
    const double reach = std::sqrt(2 * slope * V) / slope + 3 * s.sample_spacing;
    double landed_beyond_eave = 0;
    for (size_t v = 0; v < ground.positions.size(); ++v) {
        const glm::vec3 p = ground.positions[v];
        const double extra = ground.thickness[v] - ground.deposit[v];
        if (p.x > -0.25f && p.x < 0.15f && std::abs(p.z) < 0.45f) {
            EXPECT_EQ(ground.thickness[v], 0.0) << p.x << " " << p.z;
        }
        // Within the toe's reach of the eave (a segment: the pile wraps its ends).
        if (std::hypot(std::max(0.0, -0.3 - p.x), std::max(0.0, std::abs(p.z) - 0.6)) < reach) landed_beyond_eave += extra * ground.area[v] * s.density;
    }
    EXPECT_NEAR(landed_beyond_eave, roof_deposit - roof_final, 1e-6 * roof_deposit);
}

TEST(CoverDepth, WindMovesSnowToTheLeeAndConservesMass) {
    std::vector<InputMesh> scene = {plane(6, 12), box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})};
    CoverSettings calm = settings(0.1, 5, false);
    calm.sample_spacing = 0.1;
    CoverSettings windy = calm;
    windy.wind_bias = 0.5;
    windy.wind_direction = {1, 0, 0};
    windy.wind_fetch = 2.0;
    auto c0 = compute_coverage(scene, calm, nullptr);
    auto c1 = compute_coverage(scene, windy, nullptr);
    EXPECT_NEAR(c1.mass_deposited_kg, c0.mass_deposited_kg, 1e-9 * c0.mass_deposited_kg);
    const auto& g0 = c0.surfaces[0];
    const auto& g1 = c1.surfaces[0];
    auto windward = [](const glm::vec3& p) { return p.x > -1.5f && p.x < -0.6f && std::abs(p.z) < 0.4f; };
    auto leeward = [](const glm::vec3& p) { return p.x > 0.6f && p.x < 1.5f && std::abs(p.z) < 0.4f; };
    const double w1 = mean_over(g1, g1.thickness, windward), l1 = mean_over(g1, g1.thickness, leeward);
    EXPECT_LT(w1, 0.1);
    EXPECT_GT(l1, 0.1);
    const double w0 = mean_over(g0, g0.thickness, windward), l0 = mean_over(g0, g0.thickness, leeward);
    EXPECT_NEAR(w0, l0, 0.01 * w0) << "no wind: symmetric";
}
