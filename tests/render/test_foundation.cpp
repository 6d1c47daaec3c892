// Foundation renderer: Lambertian plane under a constant sky, thread
// determinism, sun irradiance, depth AOV, EXR/PNG output.
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>

using namespace snowfx;
using namespace snowfx::test;

TEST(Foundation, LambertianPlaneUnderConstantSkyIsAlbedoTimesRadiance) {
    const double a = 0.6, Lsky = 1.7;
    TestScene t = plane_scene(a);
    t.light("sky").set("radiance", glm::dvec3(Lsky));
    const render::Film f = t.render(16);
    for (int c = 0; c < 3; ++c) {
        const ImageStat s = image_stat(f, c);
        ASSERT_GT(s.se, 0);
        EXPECT_NEAR(s.mean, a * Lsky, 4 * s.se) << "channel " << c;
        // Per pixel: within 4 standard errors nearly everywhere (99.75 %, Mitsuba's criterion).
        EXPECT_GE(fraction_within(f, c, a * Lsky, 4), 0.9975);
    }
    EXPECT_EQ(f.nan_samples, 0u);
    EXPECT_FALSE(f.partial);
}

TEST(Foundation, PlaneFarFromOriginHasNoSelfShadowing) {
    // 100 m scale terrain 10 km away from the origin: shadow rays must not re-hit it.
    const double a = 0.5;
    TestScene t = plane_scene(a);
    t.geometry.meshes.clear();
    const glm::vec3 off(10000, 300, -8000);
    t.mesh(quad(100), "ground", glm::translate(glm::mat4(1), off));
    t.scene.camera.position = glm::dvec3(off) + glm::dvec3(0, 2, 0);
    t.scene.camera.look_at = glm::dvec3(off);
    t.light("sky");
    const render::Film f = t.render(16);
    const ImageStat s = image_stat(f, 1);
    EXPECT_NEAR(s.mean, a, 4 * s.se);
}

TEST(Foundation, BitIdenticalWithOneAndTwoThreads) {
    TestScene t = plane_scene(0.5);
    t.mesh(uv_sphere(0.3f, 24), "ground", glm::translate(glm::mat4(1), glm::vec3(0, 0.3f, 0)), 2);
    t.light("sky");
    t.light("sun");
    const render::Film a = t.render(8, 7, 1), b = t.render(8, 7, 2);
    for (const auto& [name, l] : a.layers) {
        const auto& other = b.layers.at(name).data;
        ASSERT_EQ(l.data.size(), other.size());
        EXPECT_EQ(0, std::memcmp(l.data.data(), other.data(), l.data.size() * sizeof(float))) << name;
    }
    // A different seed changes the noise.
    const render::Film c = t.render(8, 8, 2);
    EXPECT_NE(0, std::memcmp(layer(a, "beauty").data(), layer(c, "beauty").data(), layer(a, "beauty").size() * 4));
}

TEST(Foundation, SunIrradianceOnHorizontalPlane) {
    // Lambertian plane under a sun of irradiance E at elevation e: L = a/π · E · sin e
    // (exact for a disc that does not cross the horizon).
    const double a = 0.8, E = 2.5, el = 30;
    TestScene t = plane_scene(a);
    ParamSet& sun = t.light("sun");
    sun.set("irradiance", E);
    sun.set("elevation", el);
    sun.set("angular_diameter", 5.0);  // wide disc: also exercises cone sampling
    const render::Film f = t.render(16);
    const double expected = a / snowfx::common::kPi * E * std::sin(el * snowfx::common::kPi / 180);
    const ImageStat s = image_stat(f, 0);
    EXPECT_NEAR(s.mean, expected, 4 * s.se + 1e-6) << "se " << s.se;
}

TEST(Foundation, DepthAovIsDistanceToPlane) {
    TestScene t = plane_scene(0.5);
    t.light("sky");
    const render::Film f = t.render(4);
    const auto& d = layer(f, "depth");
    // Box filter of radius 0.5: samples stay in the pixel; depth of the pixel's
    // centre ray within the spread of the pixel footprint.
    const int W = f.width, H = f.height;
    const double tan_half = std::tan(t.scene.camera.fov / 2);
    for (int y = 0; y < H; y += 5)
        for (int x = 0; x < W; x += 5) {
            const double sx = (2 * (x + 0.5) / W - 1) * tan_half, sy = (1 - 2 * (y + 0.5) / H) * tan_half;
            const double expected = 2.0 * std::sqrt(1 + sx * sx + sy * sy);
            const double pixel = 2 * tan_half / H;  // angular size of a pixel
            EXPECT_NEAR(d[y * W + x], expected, 2.0 * pixel * 2) << x << "," << y;
        }
    EXPECT_EQ(layer(f, "object_id")[0], 1.0f);
}

TEST(Foundation, ExrAndPngAreWrittenWithMetadata) {
    TestScene t = plane_scene(0.18);
    t.light("sky");
    const render::Film f = t.render(4, 3);
    const std::string exr = std::string(SNOWFX_TEST_TMP) + "/foundation.exr";
    const std::string png = std::string(SNOWFX_TEST_TMP) + "/foundation.png";
    std::filesystem::remove(exr);
    render::write_exr(f, exr);
    render::write_png(f, png, "Standard", 0.0);
    auto in = OIIO::ImageInput::open(exr);
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.width, 32);
    EXPECT_EQ(spec.get_string_attribute("snowfx:spp"), "4");
    EXPECT_EQ(spec.get_string_attribute("snowfx:seed"), "3");
    EXPECT_EQ(spec.get_string_attribute("snowfx:partial"), "0");
    for (const char* ch : {"R", "G", "B", "variance.R", "spp.count", "depth.Z", "albedo.G", "normal.Y", "object_id.id"})
        EXPECT_GE(spec.channelindex(ch), 0) << ch;
    in->close();
    auto p = OIIO::ImageInput::open(png);
    ASSERT_TRUE(p);
    std::vector<uint8_t> px(32 * 32 * 3);
    p->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data());
    // 0.18 albedo under sky 1 renders 0.18 grey -> 118/255 (±2 for noise at 4 spp).
    double mean = 0;
    for (uint8_t v : px) mean += v;
    EXPECT_NEAR(mean / px.size(), 118, 3);
    EXPECT_THROW(render::write_png(f, png, "NoSuchView", 0), std::runtime_error);
}
