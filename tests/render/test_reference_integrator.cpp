// The wavefront (render_frame, PathStages) against the reference path
// integrator (reference_path.h): two unbiased estimators of the same image,
// so over every region of every scene their means differ by no more than k
// standard errors of the difference (the two films' variances of the mean,
// independent seeds). The scenes: white furnaces (where the reference must
// also give the exact 1), and diffuse, conductor, dielectric, coated and snow
// (with its walk) surfaces, an area light alone, sun + sky.
//
// k: all comparisons of this file together may fail a correct renderer with
// probability kFamilyAlpha (Bonferroni: each two-sided comparison at
// kFamilyAlpha / kComparisons, normal means over many pixels). The
// variances are s²/n per pixel, an upper bound for the stratified samples:
// the test errs on the safe side. It can fail: a reference whose area light
// is 3 % brighter is caught (DetectsAThreePercentBias below).
#include "render/integrator/reference_path.h"
#include "render_fixture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace snowfx;
using namespace snowfx::test;

namespace {

constexpr int kGrid = 4;             // regions per image side
constexpr int kCompared = 9;         // scenes compared region by region (the TESTs below)
constexpr int kFurnaces = 2;         // of which the reference is also checked against 1 (whole image)
constexpr int kComparisons = 3 * (kCompared * kGrid * kGrid + kFurnaces);
constexpr double kFamilyAlpha = 1e-3;
constexpr int kSpp = 256;           // per pixel, both integrators (24×24 pixels: seconds in all)

// k with P(|Z| > k) = kFamilyAlpha / kComparisons, Z standard normal.
double k_sigma() {
    const double p = kFamilyAlpha / kComparisons;
    double lo = 0, hi = 20;
    for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        (std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
    }
    return hi;
}

// Mean of a region's pixel means (channel c) and the variance of that mean.
struct RegionStat { double mean = 0, var = 0; };

RegionStat region_stat(const render::Film& f, int rx, int ry, int c) {
    const auto& b = layer(f, "beauty");
    const auto& v = layer(f, "variance");
    RegionStat s;
    const int x0 = rx * f.width / kGrid, x1 = (rx + 1) * f.width / kGrid;
    const int y0 = ry * f.height / kGrid, y1 = (ry + 1) * f.height / kGrid;
    const double n = double(x1 - x0) * double(y1 - y0);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const size_t p = size_t(y) * size_t(f.width) + size_t(x);
            s.mean += b[3 * p + size_t(c)] / n;
            s.var += v[3 * p + size_t(c)] / (n * n);
        }
    return s;
}

render::Film render_reference(const TestScene& t, int spp, uint64_t seed) {
    render::FrameJob job;
    job.scene = &t.scene;
    job.geometry = &t.geometry;
    job.camera = t.scene.camera;
    job.spp = spp;
    job.seed = seed;
    return render::render_reference(job);
}

// The largest |difference| / SE over the regions and channels of wavefront
// (seed 1) against reference (seed 2, of `ref` if given, else of t). With
// `png`, both images are written to the test folder as PNG_{wavefront,reference}.png.
double max_z(const TestScene& t, int spp, const TestScene* ref = nullptr, const std::string& png = "") {
    const render::Film wf = t.render(spp, 1);
    const render::Film rf = render_reference(ref ? *ref : t, spp, 2);
    if (!png.empty()) {
        const std::string base = std::string(SNOWFX_TEST_TMP) + "/" + png;
        render::write_png(wf, base + "_wavefront.png", t.scene.render.view, 0);
        render::write_png(rf, base + "_reference.png", t.scene.render.view, 0);
    }
    EXPECT_EQ(wf.nan_samples + wf.inf_samples, 0u);
    EXPECT_EQ(rf.nan_samples + rf.inf_samples, 0u);
    double worst = 0;
    for (int c = 0; c < 3; ++c)
        for (int ry = 0; ry < kGrid; ++ry)
            for (int rx = 0; rx < kGrid; ++rx) {
                const RegionStat a = region_stat(wf, rx, ry, c), b = region_stat(rf, rx, ry, c);
                const double se = std::sqrt(a.var + b.var);
                // A region without variance (only a constant sky seen) must agree to rounding.
                const double z = se > 0 ? std::abs(a.mean - b.mean) / se
                                        : (std::abs(a.mean - b.mean) <= 1e-6 * std::abs(a.mean) ? 0 : HUGE_VAL);
                worst = std::max(worst, z);
            }
    return worst;
}

void expect_agree(const TestScene& t, int spp) {
    const double k = k_sigma(),
                 z = max_z(t, spp, nullptr, ::testing::UnitTest::GetInstance()->current_test_info()->name());
    EXPECT_LE(z, k) << "wavefront and reference differ by " << z << " SE in a region (allowed " << k << ")";
    std::printf("[ reference ] largest region difference %.2f SE (k = %.2f)\n", z, k);
}

// The reference alone gives a furnace's exact 1 (whole image, per channel).
void expect_reference_one(const TestScene& t, int spp) {
    const render::Film f = render_reference(t, spp, 3);
    for (int c = 0; c < 3; ++c) {
        const ImageStat s = image_stat(f, c);
        ASSERT_GT(s.se, 0) << "no variance measured";
        EXPECT_NEAR(s.mean, 1.0, k_sigma() * s.se) << "channel " << c;
    }
}

// Camera 4 m away looking at a unit-radius object at (0, 1, 0) on a 0.6-albedo ground.
TestScene object_on_ground(const std::string& material) {
    TestScene t(24, 24);
    t.scene.camera.position = {0, 1.6, 4};
    t.scene.camera.look_at = {0, 0.8, 0};
    t.scene.camera.fov = 0.6;
    t.scene.render.max_depth = 12;
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(0.6)));
    t.mesh(quad(20), "ground", glm::mat4(1), 1);
    t.mesh(uv_sphere(1, 48), material, glm::translate(glm::mat4(1), glm::vec3(0, 1, 0)), 2);
    return t;
}

void sun_and_sky(TestScene& t) {
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 35.0);
    sun.set("azimuth", 30.0);
    t.light("sky").set("model", std::string("preetham"));
}

}  // namespace

TEST(ReferenceIntegrator, FurnaceAlbedoOneSphereUnderUniformSky) {
    const TestScene t = furnace_sphere_under_sky(24);
    expect_reference_one(t, kSpp);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, FurnaceInsideEmissiveSphere) {
    const TestScene t = furnace_inside_emissive_sphere(24);
    expect_reference_one(t, kSpp);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, DiffuseUnderSunAndSky) {
    TestScene t = object_on_ground("red");
    t.material("red", "diffuse").set("color", constant_texture(glm::dvec3(0.7, 0.3, 0.2)));
    sun_and_sky(t);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, RoughConductorUnderSunAndSky) {
    TestScene t = object_on_ground("gold");
    t.material("gold", "conductor").set("roughness", 0.4);
    sun_and_sky(t);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, DielectricUnderSky) {
    // Sky only: the sun's caustic through a smooth sphere is found by BSDF
    // sampling alone, too rare a spike for an honest standard error at low spp.
    TestScene t = object_on_ground("ice");
    t.material("ice", "dielectric").set("ior", 1.31);
    t.light("sky");
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, CoatedUnderSunAndSky) {
    TestScene t = object_on_ground("coated");
    ParamSet& c = t.material("coated", "coated_diffuse");
    c.set("color", constant_texture(glm::dvec3(0.2, 0.4, 0.7)));
    c.set("roughness", 0.3);
    sun_and_sky(t);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, SnowWithItsWalkUnderSunAndSky) {
    // Coefficients of a 5 mm mean free path keep the walks short (the walk is
    // the same code at any density); no glints: the reference tracks no pixel
    // footprint, and a pixel's glints average to the smooth lobe only over
    // many facet patterns, not within one pixel.
    TestScene t = object_on_ground("snow");
    ParamSet& s = t.material("snow", "snow");
    s.set("mode", std::string("coefficients"));
    s.set("sigma_t", glm::dvec3(200));
    s.set("albedo", glm::dvec3(0.995, 0.997, 0.999));
    s.set("sparkle", 0.0);
    sun_and_sky(t);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, AreaLightAlone) {
    // A 0.8 m panel facing down above the sphere: both strategies (light and
    // BSDF sampling) of a finite light, weighed by MIS.
    TestScene t = object_on_ground("grey");
    t.material("grey", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
    t.material("lamp", "diffuse").set("emission", glm::dvec3(6.0));
    t.mesh(quad(0.4f, false), "lamp", glm::translate(glm::mat4(1), glm::vec3(0.8f, 2.6f, 0.8f)), 3);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, SunAndSkyOnAnOpenGround) {
    // Mostly sky and ground to the horizon: the sky's radiance seen directly,
    // the sun and sky on the ground, the sphere's shadow.
    TestScene t = object_on_ground("white");
    t.scene.camera.look_at = {0, 1.2, 0};
    t.scene.camera.fov = 1.0;
    t.material("white", "diffuse").set("color", constant_texture(glm::dvec3(0.9)));
    sun_and_sky(t);
    expect_agree(t, kSpp);
}

TEST(ReferenceIntegrator, DetectsAThreePercentBias) {
    // The same comparison with the reference's lamp 3 % brighter must fail
    // (at 4 × kSpp: the difference is then about 8 SE, at kSpp about 4).
    auto scene = [](double emission) {
        TestScene t = object_on_ground("grey");
        t.material("grey", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
        t.material("lamp", "diffuse").set("emission", glm::dvec3(emission));
        t.mesh(quad(0.4f, false), "lamp", glm::translate(glm::mat4(1), glm::vec3(0.8f, 2.6f, 0.8f)), 3);
        return t;
    };
    const TestScene t = scene(6.0), brighter = scene(6.0 * 1.03);
    const double z = max_z(t, 4 * kSpp, &brighter);
    EXPECT_GT(z, k_sigma()) << "a 3 % brighter lamp went unnoticed";
    std::printf("[ reference ] 3 %% bias: largest region difference %.2f SE (k = %.2f)\n", z, k_sigma());
}

TEST(ReferenceIntegrator, RefusesBadInput) {
    TestScene t(8, 8);
    t.material("grey", "diffuse");
    t.mesh(quad(1), "grey");
    EXPECT_THROW(render_reference(t, 0, 1), std::runtime_error);
}
