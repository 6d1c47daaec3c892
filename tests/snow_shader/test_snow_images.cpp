// Image tests of the "snow" material through the renderer: the random walk
// runs inside real Embree objects (per-object robust scene), the path
// continues from the exit with next-event estimation.
//   - A thick (optical depth 1000), index-matched, isotropic slab under a
//     uniform sky of radiance 1, seen straight down, gives the exact
//     half-space pixel value (Chandrasekhar), within 3 standard errors plus
//     the measured cap deficit.
//   - White furnace: an omega = 1 sphere with the facet lobe and sparkle on
//     renders 1 up to the measured cap deficit (energy conservation between
//     the surface lobe and the volume).
// (This folder is not tests/snow/: a folder named "snow" would link the
// snowfx_snow plugin MODULE, which CMake refuses.)
#include "render/render_fixture.h"
#include "scene_helpers.h"
#include "snowfx/common/constants.h"

#include "media/rng.h"
#include "media/walk_counters.h"
#include "render/materials/material_registry.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <stdexcept>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// Camera straight down at the centre of the top face (y = 0.5) of a unit box.
void look_down(TestScene& t) {
    t.scene.camera.position = {0, 1.5, 0};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.02;  // radians: every pixel within 0.6 deg of straight down
}

// Furnace set-up: a radiance-1 sky, the camera framing a radius-0.5 object at
// the origin, and an omega = 1 "snow" material with the facet lobe on.
ParamSet& furnace_snow(TestScene& t, double sigma_t) {
    t.scene.camera.position = {0, 0, 3};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 0.4;  // the object fills the frame
    ParamSet& m = t.material("snow", "snow");
    set(m, "mode", std::string("coefficients"));
    set(m, "sigma_t", glm::dvec3(sigma_t));
    set(m, "albedo", glm::dvec3(1.0));
    set(m, "g", 0.85);
    set(m, "specular", 1.0);
    set(m, "roughness", 0.3);
    t.light("sky");
    return m;
}

}  // namespace

TEST(SnowImages, ThickIsotropicSlabReproducesHalfSpacePixel) {
    const double omega[] = {0.9, 0.99, 0.999}, exact[] = {0.414947, 0.752721, 0.912845};
    for (int k = 0; k < 3; ++k) {
        TestScene t(8, 8);
        look_down(t);
        ParamSet& m = t.material("slab", "snow");
        set(m, "mode", std::string("coefficients"));
        set(m, "sigma_t", glm::dvec3(1000.0));  // 1 m thick: optical depth 1000
        set(m, "albedo", glm::dvec3(omega[k]));
        set(m, "g", 0.0);
        set(m, "specular", 0.0);
        t.light("sky");  // constant radiance 1
        t.mesh(box({4.0, 1.0, 4.0}), "slab");
        media::global_walk_counters().reset();
        render::Film f = t.render(256, 3);
        const media::WalkStats ws = media::global_walk_counters().snapshot();
        ASSERT_GT(ws.walks, 0u) << "no random walks ran: the snow material's subsurface hook was not used";
        const double lost = ws.capped_weight.x / double(ws.walks);
        for (int c = 0; c < 3; ++c) {
            ImageStat s = image_stat(f, c);
            EXPECT_GE(exact[k], s.mean - 3 * s.se) << "omega=" << omega[k] << " mean " << s.mean << " se " << s.se;
            EXPECT_LE(exact[k], s.mean + lost + 3 * s.se) << "omega=" << omega[k] << " mean " << s.mean << " se " << s.se;
            EXPECT_LT(s.se, 0.01);
        }
        RecordProperty("pixel_omega_" + std::to_string(omega[k]), std::to_string(image_stat(f, 0).mean));
    }
}

TEST(SnowImages, FurnaceSphereWithFacetsAndSparkleRendersOne) {
    TestScene t(12, 12);
    ParamSet& m = furnace_snow(t, 400.0);  // optical radius 200: deep walks reach the cap
    set(m, "sparkle", 0.3);
    set(m, "sparkle_size", 0.05);
    set(m, "max_bounces", int64_t(1024));
    t.mesh(uv_sphere(0.5f, 96), "snow");
    media::global_walk_counters().reset();
    render::Film f = t.render(64, 5);
    const media::WalkStats ws = media::global_walk_counters().snapshot();
    ASSERT_GT(ws.walks, 0u);
    // Each capped walk removes its whole sample: the image deficit per sample.
    const double samples = 12.0 * 12.0 * 64.0;
    const double deficit = ws.capped_weight.x / samples;
    for (int c = 0; c < 3; ++c) {
        ImageStat s = image_stat(f, c);
        EXPECT_NEAR(s.mean + deficit, 1.0, 3 * s.se + 1e-4) << "channel " << c << " se " << s.se;
        EXPECT_GE(fraction_within(f, c, 1.0, 4.5), 0.99 - double(ws.capped) / (12.0 * 12.0)) << "channel " << c;
    }
    EXPECT_GT(ws.capped, 0u) << "the test should exercise the cap";
    RecordProperty("capped_walks", std::to_string(ws.capped));
    RecordProperty("walks", std::to_string(ws.walks));
}

// Grains are Embree sphere points: the walk runs inside each grain (an
// analytic exit), so an omega = 1 snow grain in the furnace renders 1 too
// (it rendered near-black when sphere points had no walk tracer).
TEST(SnowImages, FurnaceGrainSpherePointRendersOne) {
    TestScene t(12, 12);
    furnace_snow(t, 40.0);  // optical radius 20
    SphereSet grain;
    grain.name = "grains";
    grain.material = "snow";
    grain.object_id = 1;
    grain.xyzr = {glm::vec4(0, 0, 0, 0.5f)};
    t.geometry.spheres.push_back(grain);
    media::global_walk_counters().reset();
    render::Film f = t.render(64, 7);
    const media::WalkStats ws = media::global_walk_counters().snapshot();
    ASSERT_GT(ws.walks, 0u) << "no random walk ran inside the sphere point";
    const double deficit = ws.capped_weight.x / (12.0 * 12.0 * 64.0);
    for (int c = 0; c < 3; ++c) {
        ImageStat s = image_stat(f, c);
        EXPECT_NEAR(s.mean + deficit, 1.0, 3 * s.se + 1e-4) << "channel " << c << " se " << s.se;
    }
}

TEST(SnowImages, BadParametersRejectedNamingTheParameter) {
    ASSERT_NE(render::material_params("snow"), nullptr) << "material type \"snow\" not registered";
    struct Bad { const char* param; ParamSet::Value v; const char* mode; };
    const Bad bad[] = {{"density", -5.0, "physical"}, {"g", 1.0, "physical"}, {"ssa", 0.0, "physical"},
                       {"g", -1.2, "artist"}, {"max_bounces", int64_t(100), "physical"}};
    for (const Bad& b : bad) {
        TestScene t(2, 2);
        ParamSet& m = t.material("bad_snow", "snow");
        set(m, "mode", std::string(b.mode));
        set(m, b.param, b.v);
        t.light("sky");
        t.mesh(box({1, 1, 1}), "bad_snow");
        try {
            t.render(1);
            ADD_FAILURE() << "accepted bad " << b.param;
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find(b.param), std::string::npos) << e.what();
        }
    }
}

// The facet lobe: sample() reflects with exactly the density pdf() reports,
// pdf == f cos (so a reflected sample carries weight 1), and the energy it
// reflects, integral of f cos, is the fraction of samples that reflect
// (the rest enter the volume).
TEST(SnowSurface, FacetLobeSamplingMatchesEvalAndConservesEnergy) {
    const render::MaterialType* type = render::find_material_type("snow");
    ASSERT_NE(type, nullptr);
    for (double roughness : {0.2, 0.45, 0.8}) {
        ParamSet p = default_params(type->params);
        set(p, "roughness", roughness);
        render::MaterialContext ctx;
        ctx.name = "snow";
        auto mat = type->create(p, ctx);
        render::SurfaceHit h;
        for (float cos_o : {0.95f, 0.5f, 0.15f}) {
            const glm::vec3 wo(std::sqrt(1 - cos_o * cos_o), 0, cos_o);
            media::Rng rng(42);
            const int n = 400000;
            int reflected = 0;
            double integral = 0, integral_sq = 0;
            for (int i = 0; i < n; ++i) {
                render::BSDFSample s;
                ASSERT_TRUE(mat->sample(h, wo, float(rng.uniform()), {float(rng.uniform()), float(rng.uniform())}, &s));
                if (s.wi.z > 0) {
                    ++reflected;
                    ASSERT_NEAR(s.weight.x, 1.0f, 1e-6f);
                    ASSERT_NEAR(mat->pdf(h, wo, s.wi), mat->eval(h, wo, s.wi).x * s.wi.z, 1e-4f * s.pdf);
                } else {
                    ASSERT_NEAR(glm::length(s.wi + wo), 0.0f, 1e-6f);  // index-matched entry
                }
                // Uniform hemisphere estimate of the reflected energy.
                const double z = rng.uniform(), phi = 2 * snowfx::common::kPi * rng.uniform(), r = std::sqrt(1 - z * z);
                const glm::vec3 wi(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                const double v = mat->eval(h, wo, wi).x * z * 2 * snowfx::common::kPi;
                integral += v;
                integral_sq += v * v;
            }
            const double frac = double(reflected) / n, se_frac = std::sqrt(frac * (1 - frac) / n);
            const double mean = integral / n, se = std::sqrt((integral_sq / n - mean * mean) / n);
            EXPECT_NEAR(frac, mean, 4 * std::sqrt(se_frac * se_frac + se * se)) << "roughness " << roughness << " cos " << cos_o;
            EXPECT_GT(frac, 0.005) << "the facet lobe should reflect something";
            // Low weight near normal incidence (ice R0 = 0.018): snow is not plastic.
            if (cos_o > 0.9f) {
                EXPECT_LT(frac, 0.05) << "roughness " << roughness;
            }
        }
    }
}

// Walk random numbers come from the pixel sampler: the image is bit-identical
// for any thread count, and a different seed changes it.
TEST(SnowImages, DeterministicAcrossThreadCounts) {
    TestScene t(8, 8);
    t.scene.camera.position = {0, 1.2, 1.5};
    t.scene.camera.look_at = {0, 0.3, 0};
    ParamSet& m = t.material("snow", "snow");
    set(m, "preset", std::string("fresh"));
    set(m, "sparkle", 0.2);
    t.light("sky");
    t.mesh(box({1.0, 0.6, 1.0}), "snow");
    const render::Film a = t.render(8, 11, 1), b = t.render(8, 11, 2), c = t.render(8, 12, 2);
    EXPECT_EQ(layer(a, "beauty"), layer(b, "beauty"));
    EXPECT_NE(layer(a, "beauty"), layer(c, "beauty"));
}
