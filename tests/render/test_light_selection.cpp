// Power-weighted light selection for next-event estimation: the estimator
// stays unbiased (matches the analytic irradiance, as uniform selection
// does) and its variance drops when one light outshines the other.
#include "render/frame_scene.h"
#include "render/integrator/integrator.h"
#include "render/sampling/sampling.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"
#include "sun_sky_ground.h"

#include <cstdio>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// Diffuse ground (albedo 0.5) under a wide sun disc (60°, so BSDF samples hit
// it and MIS weights matter) and a dim point light.
constexpr float kAlbedo = 0.5f, kSunZenithDeg = 30, kPointIntensity = 0.02f;
const glm::vec3 kPointPos(0.5f, 1.0f, 0.0f);

TestScene two_lights() {
    TestScene t(4, 4);
    t.scene.render.max_depth = 1;  // direct light only: analytic answer
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(kAlbedo)));
    t.mesh(quad(2), "ground");
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 90.0 - kSunZenithDeg);
    sun.set("angular_diameter", 60.0);
    sun.set("irradiance", 1.0);
    ParamSet& pt = t.light("point");
    pt.set("position", glm::dvec3(kPointPos));
    pt.set("intensity", double(kPointIntensity));
    return t;
}

// Radiance of the ground at the origin seen from above: ρ/π · (E_sun + E_point).
// A cap of half-angle α wholly above the horizon has projected solid angle
// π sin²α cos θc, so the sun gives irradiance·cos θc on the ground.
double expected_radiance() {
    const double e_sun = std::cos(kSunZenithDeg * snowfx::common::kPi / 180);
    const glm::vec3 d = kPointPos;
    const double e_point = kPointIntensity * (d.y / glm::length(d)) / glm::dot(d, d);
    return kAlbedo / snowfx::common::kPi * (e_sun + e_point);
}

struct Estimate { double mean, variance, se; };

Estimate estimate(const render::FrameScene& fs, int n) {
    render::Ray ray;
    ray.o = {0, 2, 0};
    ray.d = {0, -1, 0};
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        render::Sampler s(0, 0, uint32_t(i), 7);
        const double v = render::trace_path(fs, ray, s, 1).L.x;
        sum += v;
        sum2 += v * v;
    }
    const double mean = sum / n, var = (sum2 / n - mean * mean) * n / (n - 1);
    return {mean, var, std::sqrt(var / n)};
}

// The sun-and-sky ground both selection tests run: a low or high sun and a
// constant sky that give the ground about the same irradiance.
SunSkyGround snow_like_ground(double elevation_deg, float albedo) {
    SunSkyGround g;
    g.elevation_deg = elevation_deg;
    g.albedo = albedo;
    g.sun_irradiance = 2.5;
    g.sky_radiance = 0.36;
    return g;
}

// Sun and sky weighed by the irradiance they give a surface facing them over
// the scene's sphere (sun 4π R² E, sky 4π R² πL), R that of sun_sky_ground.
void select_by_irradiance(render::FrameScene& fs, const SunSkyGround& g) {
    const float R = 0.5f * std::sqrt(32.0f);
    render::set_light_selection(fs, {4 * render::kPi * R * R * float(g.sun_irradiance),
                                     4 * render::kPi * render::kPi * R * R * float(g.sky_radiance)});
}

}  // namespace

TEST(LightSelection, ProbabilitiesFollowPower) {
    const TestScene t = two_lights();
    const auto fs = render::build_frame_scene(t.scene, t.geometry);
    ASSERT_EQ(fs->lights.size(), 2u);
    // Sun: 4π R² E, R = half the diagonal of the 4 m quad's bounding box; point: 4π I.
    const float R = 0.5f * std::sqrt(32.0f), p_sun = 4 * render::kPi * R * R, p_point = 4 * render::kPi * kPointIntensity;
    EXPECT_NEAR(fs->light_pmf[0], p_sun / (p_sun + p_point), 1e-4);
    EXPECT_NEAR(fs->light_pmf[1], p_point / (p_sun + p_point), 1e-4);
    EXPECT_NEAR(fs->infinite_light_pmf.at(0), fs->light_pmf[0], 0);
}

TEST(LightSelection, PowerSelectionIsUnbiasedAndLowersVariance) {
    const TestScene t = two_lights();
    auto fs = render::build_frame_scene(t.scene, t.geometry);
    const int n = 40000;
    const Estimate power = estimate(*fs, n);
    render::set_light_selection(*fs, {1.0f, 1.0f});
    ASSERT_NEAR(fs->light_pmf[0], 0.5f, 0);
    const Estimate uniform = estimate(*fs, n);
    const double L = expected_radiance();
    std::printf("expected %.6f | power: mean %.6f ± %.6f, variance %.3g | uniform: mean %.6f ± %.6f, variance %.3g\n", L,
                power.mean, power.se, power.variance, uniform.mean, uniform.se, uniform.variance);
    EXPECT_NEAR(power.mean, L, 4 * power.se) << "power-weighted selection is biased";
    EXPECT_NEAR(uniform.mean, L, 4 * uniform.se) << "uniform selection is biased";
    EXPECT_NEAR(power.mean, uniform.mean, 4 * std::hypot(power.se, uniform.se));
    // The point light contributes ~3 % of the light and has ~1 % of the power:
    // picking it half the time wastes samples. Expected variance ratio ≈ 10.
    EXPECT_LT(power.variance, 0.5 * uniform.variance);
}

// Snow-like lighting: a diffuse ground under a low sun and a constant sky that
// give it about the same irradiance. The sun weighed by the irradiance it
// gives a surface facing it (4π R² E, as the sky's 4π R² πL) is picked about
// twice as often as by pbrt-v4's π R² E, and the pixel's variance drops: a
// sky sample from next-event estimation is a poor one (uniform over the
// sphere) where BSDF sampling already finds the sky with MIS. Every sun
// elevation and albedo the test runs gives the analytic radiance either way.
TEST(LightSelection, SunOverSkyIsPickedByItsIrradiance) {
    for (const double elevation : {15.0, 28.0, 60.0}) {
        for (const float albedo : {0.2f, 0.8f}) {
            const SunSkyGround g = snow_like_ground(elevation, albedo);
            const double L_sky = g.sky_radiance;
            TestScene t = sun_sky_ground(g);
            auto fs = render::build_frame_scene(t.scene, t.geometry);
            ASSERT_EQ(fs->lights.size(), 2u);
            const int n = 16384;
            // Both weightings set here: by default the constant sky takes no
            // light samples at all (ConstantSkyIsLeftToBsdfSampling).
            select_by_irradiance(*fs, g);
            const Estimate now = estimate(*fs, n);
            const float R = 0.5f * std::sqrt(32.0f);
            render::set_light_selection(*fs, {render::kPi * R * R * 2.5f, 4 * render::kPi * render::kPi * R * R * float(L_sky)});
            const Estimate phi = estimate(*fs, n);
            const double L = sun_sky_ground_radiance(g);
            std::printf("sun %.0f° albedo %.1f: expected %.5f | irradiance-weighted %.5f ± %.5f, variance %.3g | "
                        "pbrt-v4 power %.5f ± %.5f, variance %.3g\n",
                        elevation, albedo, L, now.mean, now.se, now.variance, phi.mean, phi.se, phi.variance);
            EXPECT_NEAR(now.mean, L, 4 * now.se) << "sun " << elevation << "°";
            EXPECT_NEAR(phi.mean, L, 4 * phi.se) << "sun " << elevation << "°";
            EXPECT_LT(now.variance, 0.8 * phi.variance) << "sun " << elevation << "°, albedo " << albedo;
        }
    }
}

// A constant sky is left to BSDF sampling (its selection weight is 0, light.h):
// a cosine-weighted BSDF sample finds it with a density proportional to the
// integrand, where a light sample would be uniform over the sphere (half of
// it below the ground), and every light sample goes to the sun, whose
// estimate is then nearly constant. On the sun-and-sky ground, at every sun
// elevation and albedo run, the pixel's mean stays the analytic radiance and
// its variance is a small fraction of the irradiance-weighted selection's
// (the one before: sun 4π R² E against sky 4π R² πL).
TEST(LightSelection, ConstantSkyIsLeftToBsdfSampling) {
    for (const double elevation : {15.0, 28.0, 60.0}) {
        for (const float albedo : {0.2f, 0.8f}) {
            const SunSkyGround g = snow_like_ground(elevation, albedo);
            TestScene t = sun_sky_ground(g);
            auto fs = render::build_frame_scene(t.scene, t.geometry);
            ASSERT_EQ(fs->lights.size(), 2u);
            EXPECT_EQ(fs->light_pmf[0], 1.0f) << "the sun takes every light sample";
            EXPECT_EQ(fs->light_pmf[1], 0.0f) << "the constant sky is left to the BSDF";
            const int n = 16384;
            const Estimate now = estimate(*fs, n);
            select_by_irradiance(*fs, g);
            const Estimate before = estimate(*fs, n);
            const double L = sun_sky_ground_radiance(g);
            std::printf("sun %.0f° albedo %.1f: expected %.5f | sky left to the BSDF %.5f ± %.5f, variance %.3g | "
                        "sky sampled %.5f ± %.5f, variance %.3g (ratio %.3f)\n",
                        elevation, albedo, L, now.mean, now.se, now.variance, before.mean, before.se, before.variance,
                        now.variance / before.variance);
            EXPECT_NEAR(now.mean, L, 4 * now.se) << "sun " << elevation << "°";
            EXPECT_NEAR(before.mean, L, 4 * before.se) << "sun " << elevation << "°";
            EXPECT_LT(now.variance, 0.01 * before.variance) << "sun " << elevation << "°, albedo " << albedo;
        }
    }
}
