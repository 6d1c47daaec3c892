// Next-event estimation keeps the sampler's stratification: the light is
// chosen by the light sample's own first coordinate, rescaled within the
// light's share (Distribution1D::sample_bin_remap), so the error of a
// pixel's mean under a sun and a sky falls faster than independent
// sampling's, and the estimate stays unbiased.
//
// The error is measured honestly: R independent scramblings (seeds) of an
// n-sample estimate; the spread of their means is the true error, and the
// per-sample variance / n is what independent samples would give.
#include "render/frame_scene.h"
#include "render/integrator/integrator.h"
#include "render/sampling/distribution.h"
#include "render/sampling/sampling.h"
#include "ray_replicas.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"
#include "sun_sky_ground.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace snowfx;
using namespace snowfx::test;

namespace {

constexpr double kAlbedo = 0.5, kSky = 0.3;

// Diffuse ground under the real sun's disc (0.53°) and a constant sky, direct
// light only (an analytic answer): each sample chooses between the two.
SunSkyGround sun_and_sky_at(double sun_elevation_deg) {
    SunSkyGround g;
    g.elevation_deg = sun_elevation_deg;
    g.albedo = kAlbedo;
    g.sun_irradiance = 1.0;
    g.sky_radiance = kSky;
    return g;
}
TestScene sun_and_sky(double sun_elevation_deg) { return sun_sky_ground(sun_and_sky_at(sun_elevation_deg)); }
double expected_radiance(double sun_elevation_deg) { return sun_sky_ground_radiance(sun_and_sky_at(sun_elevation_deg)); }

using Error = RayReplicas;

Error measure(const render::FrameScene& fs, int n, int replicas) {
    render::Ray ray;
    ray.o = {0.3f, 2, -0.2f};
    ray.d = {0, -1, 0};
    return ray_replicas(fs, ray, n, replicas, 1, [](const glm::vec3& L) { return double(L.x); });
}

}  // namespace

TEST(LightStratification, RemappedChoiceIsTheBinAndUniformWithin) {
    const render::Distribution1D d({0.2f, 0.0f, 0.5f, 0.3f});
    const int m = 1 << 14;
    double sum[4] = {}, count[4] = {};
    for (int k = 0; k < m; ++k) {
        float u = (k + 0.5f) / m;
        const int bin = d.sample_bin(u);
        ASSERT_EQ(d.sample_bin_remap(&u), bin);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        sum[bin] += u;
        count[bin] += 1;
    }
    EXPECT_EQ(count[1], 0) << "a zero-probability bin was chosen";
    for (int b : {0, 2, 3}) {
        EXPECT_NEAR(count[b] / m, d.value(b) / (0.2 + 0.5 + 0.3), 2.0 / m) << "bin " << b;
        EXPECT_NEAR(sum[b] / count[b], 0.5, 1e-3) << "remapped u not uniform in bin " << b;
    }
}

// Unbiased (within 4 standard errors of the analytic radiance) at every sun
// elevation, and at 64 samples the true error variance is well below
// independent sampling's (a light chosen by an independent dimension gave
// a ratio near 1: docs/peer-noise-sources.md).
TEST(LightStratification, SunAndSkyUnbiasedAndBetterThanIndependent) {
    for (double elevation : {10.0, 28.0, 60.0, 85.0}) {
        const TestScene t = sun_and_sky(elevation);
        const auto fs = render::build_frame_scene(t.scene, t.geometry);
        ASSERT_EQ(fs->lights.size(), 2u);
        // pbrt-v4's weights (sun π R² E, sky 4π² R² L: the sky chosen most
        // often), which the thresholds below were measured with. The frame's
        // own (light.h) pick the sun more and leave less variance in the
        // choice for stratification to remove (LightSelection tests).
        render::set_light_selection(*fs, {render::kPi * 1.0f, 4 * render::kPi * render::kPi * float(kSky)});
        const double L = expected_radiance(elevation);
        const Error e = measure(*fs, 64, 1000);
        std::printf("elevation %4.0f: expected %.6f, mean %.6f ± %.6f, error variance %.3g (independent %.3g, ratio %.3f)\n",
                    elevation, L, e.mean, e.se, e.rqmc_variance, e.mc_variance, e.rqmc_variance / e.mc_variance);
        EXPECT_NEAR(e.mean, L, 4 * e.se) << "elevation " << elevation;
        EXPECT_LT(e.rqmc_variance, 0.5 * e.mc_variance) << "elevation " << elevation << ": no stratification gain";
        // With a low sun the sky's light samples carry much of the variance:
        // chosen by an independent dimension they measured a ratio of 0.077
        // (0.042 chosen by the sample's own coordinate; the ratio's standard
        // error over 1000 replicas is about 5 % of it).
        if (elevation == 10.0) {
            EXPECT_LT(e.rqmc_variance, 0.06 * e.mc_variance) << "light choice not stratified";
        }
    }
}

// The sun's disc gives exactly its irradiance: its radiance comes from the
// cone it is sampled in (the float cos of the half-angle; the real sun's
// 1 - cos α is a few hundred float steps, and the exact angle's sin²α put
// the irradiance 0.25 % low). The sun alone is an almost constant estimate:
// a 0.05 % tolerance is many standard errors.
TEST(LightStratification, SunDiscGivesItsIrradiance) {
    for (double diameter : {0.1, 0.53, 2.0}) {
        TestScene t(4, 4);
        t.scene.render.max_depth = 1;
        t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(kAlbedo)));
        t.mesh(quad(2), "ground");
        ParamSet& sun = t.light("sun");
        sun.set("elevation", 90.0);
        sun.set("angular_diameter", diameter);
        sun.set("irradiance", 1.0);
        const auto fs = render::build_frame_scene(t.scene, t.geometry);
        // A cap of half-angle α about the normal: projected solid angle π sin²α.
        const double L = kAlbedo / snowfx::common::kPi;
        const Error e = measure(*fs, 64, 16);
        std::printf("sun diameter %.2f: expected %.7f, mean %.7f ± %.2g\n", diameter, L, e.mean, e.se);
        EXPECT_NEAR(e.mean, L, 5e-4 * L) << "diameter " << diameter;
    }
}

// Two sample counts: the true error variance falls faster than 1/n (the
// independent-sampling rate) between 16 and 256 samples.
TEST(LightStratification, ErrorFallsFasterThanIndependent) {
    const TestScene t = sun_and_sky(28.0);
    const auto fs = render::build_frame_scene(t.scene, t.geometry);
    const Error lo = measure(*fs, 16, 48), hi = measure(*fs, 256, 48);
    const double slope = std::log(hi.rqmc_variance / lo.rqmc_variance) / std::log(256.0 / 16.0);
    std::printf("error variance 16 spp %.3g, 256 spp %.3g: slope %.2f (independent: -1)\n", lo.rqmc_variance,
                hi.rqmc_variance, slope);
    EXPECT_LT(slope, -1.25);
}
