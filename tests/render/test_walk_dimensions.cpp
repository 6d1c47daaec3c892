// The snow's random walk draws a fixed number of the pixel sampler's
// dimensions (the seed of its own stream), whatever its length: the
// dimensions that follow it (the light sample and the exit lobe's sample at
// the walk's exit) are then the same in every sample of a pixel, so they
// stay stratified over the pixel's samples. A walk drawing the sampler per
// step would shift them by its length and turn them into plain random
// numbers (docs/peer-noise-sources.md, "Why the noise fell faster in Cycles at
// low spp").
#include "render/frame_scene.h"
#include "render/integrator/integrator.h"
#include "render/sampling/sampling.h"
#include "ray_replicas.h"
#include "render_fixture.h"

#include <set>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// A snow ball of 20 mean free paths' radius (albedo 1: no walk is absorbed,
// and short enough that none is capped) under a sky.
TestScene snow_ball(double roughness) {
    TestScene t(4, 4);
    ParamSet& s = t.material("snow", "snow");
    s.set("mode", std::string("coefficients"));
    s.set("sigma_t", glm::dvec3(20));
    s.set("albedo", glm::dvec3(1));
    s.set("roughness", roughness);
    s.set("sparkle", 0.0);
    t.mesh(uv_sphere(1, 48), "snow");
    t.light("sky");
    return t;
}

}  // namespace

// At max_depth 1 a path that walked ends at its walk's exit, where the next
// bounce would draw its light sample: every walk, short or long, must leave
// the sampler at the same dimension, from normal to grazing incidence and
// for smooth and rough facets.
TEST(WalkDimensions, ExitDimensionDoesNotDependOnTheWalksLength) {
    for (double roughness : {0.1, 0.45, 0.9}) {
        const TestScene t = snow_ball(roughness);
        const auto fs = render::build_frame_scene(t.scene, t.geometry);
        for (double offset : {0.0, 0.5, 0.9, 0.99}) {  // impact parameter: normal to grazing incidence
            render::Ray ray;
            ray.o = {float(offset), 3, 0.1f};
            ray.d = {0, -1, 0};
            std::set<uint32_t> dims;
            uint64_t fewest = ~0ull, most = 0;
            for (uint32_t i = 0; i < 256; ++i) {
                render::Sampler s(1, 2, i, 7);
                const render::PathResult r = render::trace_path(*fs, ray, s, 1);
                // A walk casts a ray per step; a facet reflection casts at
                // most three (camera, shadow, reflected): more is a walk.
                if (r.rays <= 4) continue;
                dims.insert(s.dimension());
                fewest = std::min(fewest, r.rays);
                most = std::max(most, r.rays);
            }
            const std::string where = "roughness " + std::to_string(roughness) + ", offset " + std::to_string(offset);
            ASSERT_FALSE(dims.empty()) << where << ": no sample walked";
            EXPECT_GT(most, 4 * fewest) << where << ": the walks' lengths hardly differ, the test shows nothing";
            EXPECT_EQ(dims.size(), 1u) << where << ": walks of " << fewest << " to " << most
                                       << " rays left the sampler at " << dims.size() << " different dimensions";
        }
    }
}


// What that buys: the light sample at the exit of a walk under the sun and a
// sky stays stratified over a pixel's samples, so the true error variance of
// a 64-sample mean on thick snow is well below independent sampling's
// (measured: 0.24 of it seen from above, 0.07 at 20 degrees; the ratio's
// standard error over 200 scramblings is about 10 % of it). A walk that drew
// one dimension per step from the pixel sampler left the exits' light
// samples unstratified: 0.99 seen from above.
TEST(WalkDimensions, ExitLightSampleStaysStratified) {
    TestScene t(4, 4);
    t.material("snow", "snow").set("sparkle", 0.0);  // the default preset, its facets smooth
    t.mesh(uv_sphere(1, 64), "snow", glm::translate(glm::mat4(1), glm::vec3(0, -1, 0)));
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 28.0);
    sun.set("irradiance", 2.5);
    t.light("sky").set("radiance", glm::dvec3(0.3, 0.37, 0.5));
    auto fs = render::build_frame_scene(t.scene, t.geometry);
    // The sun and the sky both light-sampled (main's weights before stop 38:
    // sun 4π R² E, sky 4π² R² L; R cancels), which the thresholds were
    // measured with: by default the constant sky is left to the exit lobe's
    // samples (light.h) and the sun's tiny disc leaves the light sample
    // almost nothing to stratify (ratio 1.03 from above).
    render::set_light_selection(*fs, {4 * render::kPi * 2.5f,
                                      4 * render::kPi * render::kPi * (0.2126f * 0.3f + 0.7152f * 0.37f + 0.0722f * 0.5f)});
    for (bool grazing : {false, true}) {
        render::Ray ray;
        ray.d = grazing ? glm::normalize(glm::vec3(0, -0.34f, 0.94f)) : glm::vec3(0, -1, 0);
        ray.o = glm::vec3(0.0f, 0.0f, 0.01f) - 3.0f * ray.d;
        const RayReplicas r = ray_replicas(*fs, ray, 64, 200, 8, [](const glm::vec3& L) {
            return 0.2126 * L.x + 0.7152 * L.y + 0.0722 * L.z;  // luminance
        });
        const double rqmc = r.rqmc_variance, mc = r.mc_variance;
        std::printf("%s: mean %.4f, relative error of a 64-sample mean %.4f (independent samples %.4f), ratio %.3f\n",
                    grazing ? "20 degrees" : "from above", r.mean, std::sqrt(rqmc) / r.mean, std::sqrt(mc) / r.mean,
                    rqmc / mc);
        EXPECT_LT(rqmc, 0.45 * mc) << (grazing ? "20 degrees" : "from above") << ": the exit's light sample is not stratified";
    }
}
