// Orthographic and environment (latitude-longitude) cameras: their rays, and
// images whose exact answer is an area (orthographic) or a solid angle
// (environment) of a black sphere against a sky of radiance 1.
#include "render/camera/camera.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <cmath>

using namespace snowfx;
using namespace snowfx::test;

namespace {

CameraDesc camera_desc(const std::string& type) {
    CameraDesc d;
    d.type = type;
    d.position = {1, 2, 3};
    d.look_at = {1, 2, 2};  // looking along -z: right = +x, up = +y
    d.up = {0, 1, 0};
    d.view_height = 4;
    return d;
}

// A black analytic sphere against the constant sky of radiance 1.
TestScene black_sphere_in_sky(int w, int h, glm::vec3 centre, float radius) {
    TestScene t(w, h);
    t.scene.render.max_depth = 2;
    t.material("black", "diffuse").set("color", constant_texture(glm::dvec3(0)));
    t.light("sky");  // constant model, radiance 1
    SphereSet s;
    s.name = "ball";
    s.xyzr = {glm::vec4(centre, radius)};
    s.material = "black";
    s.object_id = 2;
    t.geometry.spheres.push_back(s);
    return t;
}

}  // namespace

TEST(OrthographicCamera, RaysAreParallelAndSpanTheView) {
    const render::Camera cam(camera_desc("orthographic"), 200, 100);  // view 8 m x 4 m
    const glm::vec2 lens(0.5f);
    for (glm::vec2 film : {glm::vec2(0, 0), glm::vec2(200, 100), glm::vec2(100, 50), glm::vec2(37.5f, 81.25f)}) {
        const render::Ray r = cam.generate(film, lens, 0.5f);
        EXPECT_NEAR(r.d.x, 0, 1e-7);
        EXPECT_NEAR(r.d.y, 0, 1e-7);
        EXPECT_NEAR(r.d.z, -1, 1e-7);
        // Film x to the right (+x), film y downwards (-y), 8 m by 4 m about (1, 2).
        EXPECT_NEAR(r.o.x, 1 + (film.x / 200 - 0.5) * 8, 1e-5);
        EXPECT_NEAR(r.o.y, 2 - (film.y / 100 - 0.5) * 4, 1e-5);
        EXPECT_NEAR(r.o.z, 3, 1e-6);
    }
}

TEST(EnvironmentCamera, DirectionsFollowTheLatitudeLongitudeMapping) {
    const int W = 64, H = 32;
    const render::Camera cam(camera_desc("environment"), W, H);
    const glm::vec3 fwd(0, 0, -1), right(1, 0, 0), up(0, 1, 0);
    for (int y = 0; y <= H; y += 4)
        for (int x = 0; x <= W; x += 4) {
            const render::Ray r = cam.generate(glm::vec2(x, y), glm::vec2(0.5f), 0);
            EXPECT_NEAR(glm::length(r.d), 1, 1e-6);
            EXPECT_EQ(r.o, glm::vec3(1, 2, 3));
            const double theta = snowfx::common::kPi * y / H, phi = 2 * snowfx::common::kPi * (double(x) / W - 0.5);
            EXPECT_NEAR(std::acos(std::clamp(double(glm::dot(r.d, up)), -1.0, 1.0)), theta, 2e-3) << x << "," << y;
            if (y > 0 && y < H) {  // azimuth from forward towards right
                EXPECT_NEAR(std::sin(phi), glm::dot(r.d, right) / std::sin(theta), 1e-5) << x << "," << y;
                EXPECT_NEAR(std::cos(phi), glm::dot(r.d, fwd) / std::sin(theta), 1e-5) << x << "," << y;
            }
        }
    // The image centre looks forward, the top row up, the bottom row down.
    EXPECT_NEAR(glm::dot(cam.generate(glm::vec2(W / 2, H / 2), glm::vec2(0.5f), 0).d, fwd), 1, 1e-6);
    EXPECT_NEAR(glm::dot(cam.generate(glm::vec2(3, 0), glm::vec2(0.5f), 0).d, up), 1, 1e-6);
    EXPECT_NEAR(glm::dot(cam.generate(glm::vec2(9, H), glm::vec2(0.5f), 0).d, up), -1, 1e-6);
}

// Orthographic: the sphere's image is a disc of its radius wherever it is, so
// the image mean is exactly 1 - πr² / (view area); pixels wholly outside the
// disc are exactly 1, wholly inside exactly 0 (the box filter keeps each
// sample in its pixel).
TEST(OrthographicCamera, BlackSphereCoversExactlyItsDisc) {
    const int W = 96, H = 64;
    const float view_h = 2.0f, view_w = view_h * W / H, r = 0.37f;
    const glm::vec3 c(0.61f, -0.23f, -5.0f);  // off centre: right and below
    TestScene t = black_sphere_in_sky(W, H, c, r);
    t.scene.camera.type = "orthographic";
    t.scene.camera.position = {0, 0, 3};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.view_height = view_h;
    const render::Film f = t.render(16);
    const ImageStat s = image_stat(f, 1);
    const double expected = 1 - snowfx::common::kPi * r * r / (view_w * view_h);
    EXPECT_NEAR(s.mean, expected, 3 * s.se + 1e-6) << "se " << s.se;
    EXPECT_GT(s.se, 0);  // edge pixels are noisy: the test has power
    const auto& b = layer(f, "beauty");
    const float px = view_h / H;  // pixel size, m
    int inside = 0, outside = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float X = (x + 0.5f) * px - view_w / 2, Y = view_h / 2 - (y + 0.5f) * px;
            const float d = std::hypot(X - c.x, Y - c.y);
            const float v = b[3 * (y * W + x) + 1];
            if (d < r - 0.75f * px) { EXPECT_EQ(v, 0.0f) << x << "," << y; ++inside; }
            if (d > r + 0.75f * px) { EXPECT_EQ(v, 1.0f) << x << "," << y; ++outside; }
        }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 100);
}

// Environment: the solid-angle-weighted sum of the pixels is 4π minus the
// sphere's cap 2π(1 - cos α), sin α = r / D. Each pixel averages its
// (azimuth, polar) rectangle uniformly, so the weighted sum differs from the
// solid-angle integral only through sin θ varying across edge pixels: that
// bound is added to 3 SE.
TEST(EnvironmentCamera, BlackSphereCoversExactlyItsSolidAngle) {
    const int W = 192, H = 96;
    const glm::vec3 dir = glm::normalize(glm::vec3(0.5f, 0.6f, -0.4f));  // above the horizon, front right
    const float D = 4, r = 1.1f;
    TestScene t = black_sphere_in_sky(W, H, D * dir, r);
    t.scene.camera.type = "environment";
    t.scene.camera.position = {0, 0, 0};
    t.scene.camera.look_at = {0, 0, -1};
    const render::Film f = t.render(16);
    const auto& b = layer(f, "beauty");
    const auto& var = layer(f, "variance");
    double sum = 0, sum_var = 0, bias_bound = 0;
    const double dphi = 2 * snowfx::common::kPi / W, dth = snowfx::common::kPi / H;
    for (int y = 0; y < H; ++y) {
        const double t0 = y * dth, t1 = (y + 1) * dth;
        const double omega = dphi * (std::cos(t0) - std::cos(t1));  // the pixel's solid angle
        const double s_min = std::min(std::sin(t0), std::sin(t1)), s_max = std::max({std::sin(t0), std::sin(t1),
                                                                                   y == H / 2 ? 1.0 : 0.0});
        for (int x = 0; x < W; ++x) {
            const size_t p = size_t(y * W + x);
            sum += omega * b[3 * p + 1];
            sum_var += omega * omega * var[3 * p + 1];
            const float v = b[3 * p + 1];
            if (v > 0 && v < 1) bias_bound += omega * (s_max - s_min) / std::max(s_min, 1e-9);
        }
    }
    const double cap = 2 * snowfx::common::kPi * (1 - std::sqrt(1 - (r / D) * (r / D)));
    const double se = std::sqrt(sum_var);
    EXPECT_NEAR(sum, 4 * snowfx::common::kPi - cap, 3 * se + bias_bound) << "se " << se << " bias bound " << bias_bound;
    EXPECT_LT(bias_bound, 0.01 * cap);  // the bound is small next to what is measured
    // The sphere is seen where the mapping says: the pixel of its centre is black.
    const double theta = std::acos(dir.y), phi = std::atan2(dir.x, -dir.z);  // from forward (-z) towards +x
    const int cx = int((phi / (2 * snowfx::common::kPi) + 0.5) * W), cy = int(theta / snowfx::common::kPi * H);
    EXPECT_EQ(b[3 * size_t(cy * W + cx) + 1], 0.0f);
}
