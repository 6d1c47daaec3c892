// Occlusion: the overhang ("table") test and self-occlusion (docs/cover.md checks 4, 5).
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <map>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

// A plate 1 m wide in x and 5 m long in z, its underside at height H, over the ground.
std::vector<InputMesh> table_scene(float H) {
    return {plane(6, 6), box({-0.5f, H, -2.5f}, {0.5f, H + 0.05f, 2.5f}, "plate", 2)};
}

// Expected exposure of a ground point at signed distance x outside the edge of
// a half-plane occluder at height H, for a vertical cone of half-angle sigma:
// cosine-weighted fraction of the cap whose rays pass beyond the edge. Direct
// quadrature, independent of the plugin's sampling.
double expected_exposure(double x, double H, double sigma_deg) {
    const double cs = std::cos(sigma_deg * snowfx::common::kPi / 180.0);
    const int nt = 200, np = 200;
    double open = 0, seen = 0;
    for (int i = 0; i < nt; ++i) {
        double ct = 1 - (i + 0.5) / nt * (1 - cs), st = std::sqrt(1 - ct * ct);
        for (int j = 0; j < np; ++j) {
            double phi = 2 * snowfx::common::kPi * (j + 0.5) / np;
            double dx = st * std::cos(phi);  // + = away from the plate
            open += ct;
            // The ray crosses height H at horizontal offset x + H*dx/ct; blocked if that is under the plate.
            if (x + H * dx / ct > 0) seen += ct;
        }
    }
    return seen / open;
}

}  // namespace

TEST(CoverOcclusion, NoSnowUnderAPlateWithAVerticalFall) {
    CoverSettings s;
    s.depth = 0.1;
    s.spread_deg = 0;
    s.sample_spacing = 0.05;
    s.cohesion = 0;  // the deposit alone (cohesion rounds the cap near the rim: test_cohesion.cpp)
    auto cov = compute_coverage(table_scene(1.0f), s, nullptr);
    const auto& ground = cov.surfaces[0];
    const auto& plate = cov.surfaces[1];
    int under = 0;
    for (size_t v = 0; v < ground.positions.size(); ++v) {
        glm::vec3 p = ground.positions[v];
        if (std::abs(p.x) < 0.49f && std::abs(p.z) < 2.4f) {
            EXPECT_EQ(ground.thickness[v], 0.0) << p.x;
            ++under;
        }
        if (std::abs(p.x) > 0.51f) {
            EXPECT_NEAR(ground.thickness[v], 0.1, 1e-6) << p.x << " " << p.z;
        }
    }
    EXPECT_GT(under, 100);
    // The plate's top (its interior, where the normals are vertical) gets h0.
    auto top = [](const glm::vec3& p) { return p.y > 1.04f && std::abs(p.x) < 0.45f && std::abs(p.z) < 2.45f; };
    EXPECT_NEAR(mean_over(plate, plate.thickness, top), 0.1, 1e-6);
}

TEST(CoverOcclusion, ConePenumbraMatchesHTanSigma) {
    const float H = 1.0f;
    const double sigma = 20.0;
    CoverSettings s;
    s.depth = 0.1;
    s.spread_deg = sigma;
    s.rays = 256;
    s.stability = false;  // snow sliding off the plate's sides would land in the penumbra
    s.sample_spacing = 0.04;
    auto cov = compute_coverage(table_scene(H), s, nullptr);
    const auto& ground = cov.surfaces[0];
    const double pen = H * std::tan(sigma * snowfx::common::kPi / 180.0);
    int checked = 0;
    for (size_t v = 0; v < ground.positions.size(); ++v) {
        glm::vec3 p = ground.positions[v];
        if (std::abs(p.z) > 0.5f) continue;  // far from the plate's ends: a half-plane edge
        const double x = std::abs(p.x) - 0.5;  // outside the edge > 0
        const double got = ground.exposure[v];
        if (x < -pen - 0.02) {
            EXPECT_EQ(got, 0.0) << "beyond the penumbra under the plate, x = " << x;
        }
        if (x > pen + 0.02 && x < 2.0) {
            EXPECT_NEAR(got, 1.0, 1e-6) << "open, x = " << x;
        }
        // Inside: the cosine-weighted visible fraction of the cone. 256 stratified rays;
        // a random shift per sample gives errors well under 0.03 (1/sqrt(256) / 2).
        if (std::abs(x) < pen + 0.02) {
            static std::map<double, double> cache;  // ground rows share x
            auto it = cache.find(x);
            if (it == cache.end()) it = cache.emplace(x, expected_exposure(x, H, sigma)).first;
            EXPECT_NEAR(got, it->second, 0.03) << "x = " << x;
            ++checked;
        }
    }
    EXPECT_GT(checked, 50) << "the penumbra is resolved by the resampled ground";
}

TEST(CoverOcclusion, SelfOcclusionOfAFoldedSurface) {
    // An overhanging ledge of the same target mesh: a "7" profile extruded in z.
    InputMesh m;
    m.positions = {{0, 0, -1}, {0, 0, 1}, {0, 1, -1}, {0, 1, 1}, {-1, 1, -1}, {-1, 1, 1}, {1, 0, -1}, {1, 0, 1}};
    // Floor 0-1-7-6 facing up; wall 0-2-3-1 facing -x... ledge 2-4-5-3 at y=1 facing up (over x < 0);
    // the floor extends to x = 1 beyond the wall; a second floor under the ledge at y=0, x<0.
    m.positions.push_back({-1, 0, -1});
    m.positions.push_back({-1, 0, 1});
    m.indices = {0, 1, 7, 0, 7, 6,   // floor x in [0, 1]
                 8, 9, 1, 8, 1, 0,   // floor under the ledge, x in [-1, 0]
                 2, 5, 3, 2, 4, 5};  // ledge at y = 1 over x in [-1, 0]
    m = finish(m, "fold", 1);
    CoverSettings s;
    s.spread_deg = 0;
    s.sample_spacing = 0.1;
    std::vector<InputMesh> scene = {m};
    auto cov = compute_coverage(scene, s, nullptr);
    const auto& c = cov.surfaces[0];
    for (size_t v = 0; v < c.positions.size(); ++v) {
        glm::vec3 p = c.positions[v];
        if (p.y < 0.5f && p.x < -0.01f && p.x > -0.99f && std::abs(p.z) < 0.99f) {
            EXPECT_EQ(c.thickness[v], 0.0) << "under the ledge";
        }
        if (p.y > 0.5f || p.x > 0.01f) {
            EXPECT_NEAR(c.thickness[v], s.depth, 1e-6) << "open";
        }
    }
}
