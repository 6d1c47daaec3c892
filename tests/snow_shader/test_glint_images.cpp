// Glints through the renderer: sunlit snow seen obliquely, glints on by
// default. They converge: a 64-spp and a 256-spp render (independent
// seeds) estimate the same image — the whole-image and region means within
// their standard errors and every pixel by a Sidak-corrected Z-test
// (stats/compare.h, as `snowfx compare`) — and the 256-spp render has no
// firefly (no pixel whose standard error is a visible fraction of the
// image). And they are there: many pixels differ from the smooth lobe's
// render by far more than their noise (their mean: test_glints.cpp).
#include "render/render_fixture.h"
#include "scene_helpers.h"

#include "scene/primitives.h"
#include "stats/compare.h"

#include <gtest/gtest.h>
#include <algorithm>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// 40 x 24 pixels of a snow slab towards a low sun (the glints' forward
// highlight and its tail), 1 mm facets, short walks (omega 0.99) to keep it cheap.
TestScene glint_scene(double sparkle) {
    TestScene t(40, 24);
    t.scene.render.max_depth = 4;
    t.scene.camera.position = {0, 0.5, 1.2};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 0.5;
    ParamSet& m = t.material("snow", "snow");
    set(m, "mode", std::string("coefficients"));
    set(m, "sigma_t", glm::dvec3(3000.0));
    set(m, "albedo", glm::dvec3(0.99));
    set(m, "g", 0.85);
    set(m, "sparkle_size", 1e-3);
    if (sparkle != 1) set(m, "sparkle", sparkle);
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 25.0);
    sun.set("azimuth", 180.0);  // in front of the camera: towards -z
    sun.set("irradiance", 2.5);
    ParamSet& sky = t.light("sky");
    sky.set("radiance", glm::dvec3(0.2, 0.25, 0.35));
    ParamSet p = default_params(*primitive_params("box"));
    p.set("size", glm::dvec3(6, 0.2, 6));
    t.mesh(std::make_shared<TriangleMesh>(make_primitive("box", p)), "snow",
           glm::translate(glm::mat4(1), glm::vec3(0, -0.1f, 0)));
    return t;
}

stats::EstimateImage estimates(const render::Film& f) {
    stats::EstimateImage e;
    e.width = f.width;
    e.height = f.height;
    e.variance_source = "variance";
    const auto& b = layer(f, "beauty");
    const auto& v = layer(f, "variance");
    const char* names[] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        stats::ChannelEstimate ch;
        ch.name = names[c];
        for (size_t p = 0; p < size_t(f.width) * f.height; ++p) {
            ch.mean.push_back(b[3 * p + size_t(c)]);
            ch.var_of_mean.push_back(v[3 * p + size_t(c)]);
        }
        e.channels.push_back(ch);
    }
    return e;
}

}  // namespace

TEST(GlintImages, ConvergeBetweenSppLevelsWithoutFireflies) {
    const TestScene t = glint_scene(1.0);
    const render::Film low = t.render(64, 1), high = t.render(256, 2);
    const stats::EstimateImage el = estimates(low), eh = estimates(high);
    const std::vector<unsigned char> all(size_t(low.width) * low.height, 1);
    const stats::CompareResult r = stats::compare(el, eh, all, stats::CompareOptions());
    EXPECT_TRUE(r.pixel_test.pass) << "pixels accepted " << r.pixel_test.accepted << " of " << r.pixel_test.pixels;
    for (const auto& m : r.mean_tests)
        EXPECT_TRUE(m.pass) << m.where << " " << m.channel << ": " << m.test_mean << " vs " << m.ref_mean << " (z " << m.z << ")";
    // Fireflies: a pixel whose value rests on a few samples has a standard
    // error close to its own value (one outlier among N samples: s.e. = the
    // mean). A glint converges instead: its samples vary by a bounded factor
    // across the pixel, so at 256 spp its relative s.e. is that factor / 16.
    // Every pixel's value must rest on more than 16 samples' worth.
    const auto& b = layer(high, "beauty");
    const auto& v = layer(high, "variance");
    double worst = 0;
    for (size_t p = 0; p < size_t(high.width) * high.height; ++p)
        if (b[3 * p + 1] > 0) worst = std::max(worst, std::sqrt(double(v[3 * p + 1])) / double(b[3 * p + 1]));
    EXPECT_LT(worst, 0.25) << "a pixel at 256 spp still has a relative s.e. of " << worst;
    RecordProperty("worst_relative_se_256", std::to_string(worst));
    RecordProperty("pixels_accepted", std::to_string(r.pixel_test.accepted) + "/" + std::to_string(r.pixel_test.pixels));
}

TEST(GlintImages, SparkleIsThereByDefault) {
    // Per-pixel differences need the honest variance of the mean: 16
    // independently scrambled replicas of 16 samples (s^2/n overstates the
    // variance of these stratified samples several times).
    TestScene on = glint_scene(1.0), off = glint_scene(0.0);
    on.scene.render.replicas = off.scene.render.replicas = 16;
    const render::Film glinting = on.render(256, 3), smooth = off.render(256, 3);
    const auto& bg = layer(glinting, "beauty");
    const auto& bs = layer(smooth, "beauty");
    const auto& vg = layer(glinting, "variance");
    const auto& vs = layer(smooth, "variance");
    const size_t n = size_t(glinting.width) * glinting.height;
    size_t brighter = 0, darker = 0;
    for (size_t p = 0; p < n; ++p) {
        const double d = bg[3 * p + 1] - bs[3 * p + 1], se = std::sqrt(vg[3 * p + 1] + vs[3 * p + 1]);
        if (d > 5 * se) ++brighter;
        if (d < -5 * se) ++darker;
    }
    // Glints: a few pixels much brighter, the rest a little darker (their
    // facets point elsewhere) than the smooth lobe.
    EXPECT_GT(brighter, n / 100) << "no glints: " << brighter << " of " << n << " pixels brighter";
    EXPECT_GT(darker, n / 100) << darker << " of " << n << " pixels darker";
    RecordProperty("glint_pixels", std::to_string(brighter) + "/" + std::to_string(n));
}
