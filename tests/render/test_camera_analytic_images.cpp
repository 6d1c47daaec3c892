// Analytic images of the orthographic and environment cameras, set up apart
// from test_cameras.cpp (which uses a black sphere in a sky): an emissive
// square seen by an orthographic camera covers each pixel by exactly the
// fraction of the pixel it overlaps (edges falling at arbitrary fractions of
// a pixel, the square turned to face +X, near the origin and 1e4 m out); a
// latitude-longitude image of a constant sky is that radiance in every
// pixel; and an emissive square panel in a generic direction, seen by a
// tilted environment camera, subtends the closed-form solid angle of a
// rectangle, 4 asin(ab / sqrt((a² + 4d²)(b² + 4d²))).
#include "render/camera/camera.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// Overlap of [a0, a1] and [b0, b1].
double overlap(double a0, double a1, double b0, double b1) { return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)); }

// A 1 m square of radiance 1, facing +X, centred at `c`; the camera looks
// along -X from 4 m away, so image right = -Z and image up = +Y.
void square_footprint(glm::dvec3 c, double tolerance_m) {
    const int W = 47, H = 41;  // 0.0426 m pixels: the edges split pixels at uneven fractions
    const double view_h = 1.75, px = view_h / H, view_w = px * W;
    const glm::dvec3 shift(0.013, -0.021, 0.008);  // the square is off the image centre
    TestScene t(W, H);
    t.scene.render.max_depth = 1;
    ParamSet& lamp = t.material("lamp", "diffuse");
    lamp.set("emission", glm::dvec3(1.0));
    lamp.set("color", constant_texture(glm::dvec3(0)));
    const glm::dmat4 xf =
        glm::translate(glm::dmat4(1), c + shift) * glm::rotate(glm::dmat4(1), -0.5 * common::kPi, glm::dvec3(0, 0, 1));
    t.mesh(quad(0.5f), "lamp", glm::mat4(xf));
    t.scene.camera.type = "orthographic";
    t.scene.camera.position = c + glm::dvec3(4, 0, 0);
    t.scene.camera.look_at = c;
    t.scene.camera.up = {0, 1, 0};
    t.scene.camera.view_height = view_h;
    const render::Film f = t.render(64);
    const auto& b = layer(f, "beauty");
    const auto& var = layer(f, "variance");
    double area = 0, area_var = 0;
    int interior = 0, partial = 0, outside = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            // Pixel (x, y) in the camera's plane: u along image right (-Z), v up (+Y), about c.
            const double u0 = x * px - view_w / 2, v1 = view_h / 2 - y * px;
            // The square's extent in (u, v): u = -(z - c.z), v = y - c.y.
            const double su0 = -shift.z - 0.5, su1 = -shift.z + 0.5, sv0 = shift.y - 0.5, sv1 = shift.y + 0.5;
            double cover = overlap(u0, u0 + px, su0, su1) * overlap(v1 - px, v1, sv0, sv1) / (px * px);
            if (cover > 1 - 1e-9) cover = 1;  // the overlaps' rounding, not a partial pixel
            const size_t p = size_t(y * W + x);
            const double v = b[3 * p + 1], se = std::sqrt(var[3 * p + 1]);
            area += v * px * px;
            area_var += var[3 * p + 1] * px * px * px * px;
            // A pixel whose edge lies within `tolerance_m` of the square's edge may be off by that strip.
            const double strip = 2 * tolerance_m / px;
            if (cover == 0 && strip == 0) { EXPECT_EQ(v, 0.0) << x << "," << y; ++outside; }
            else if (cover == 1 && strip == 0) { EXPECT_EQ(v, 1.0) << x << "," << y; ++interior; }
            else {
                // Edge pixels: the mean of 64 0/1 samples of a (0, 2)-net (every 1/64-wide strip of the
                // pixel holds one sample), so a strip-shaped cover is met to 1/64 and a corner's to a
                // few 1/64; 4 of the stored SE (s²/n, an upper bound) on top, and the float strip.
                const bool corner = overlap(u0, u0 + px, su0, su1) < px && overlap(v1 - px, v1, sv0, sv1) < px;
                const double quantum = (corner ? 3.0 : 1.0) / 64;
                EXPECT_NEAR(v, cover, 4 * se + quantum + strip + 1e-6) << x << "," << y << " covered " << cover;
                if (cover > 0 && cover < 1) ++partial;
            }
        }
    // The image integrates the emitted radiance over the view: exactly the square's 1 m², within
    // 3 SE plus the perimeter times the coordinates' float resolution.
    EXPECT_NEAR(area, 1.0, 3 * std::sqrt(area_var) + 4 * tolerance_m) << "se " << std::sqrt(area_var);
    EXPECT_GT(partial, 60);  // the edges were crossed at many fractions: the test has power
    if (tolerance_m == 0) {
        EXPECT_GT(interior, 400);
        EXPECT_GT(outside, 800);
    }
}

}  // namespace

TEST(CameraAnalyticImages, OrthographicSquareCoversItsExactPixelFractions) {
    square_footprint(glm::dvec3(0.0), 0.0);
    square_footprint(glm::dvec3(0.37, -1.2, 2.5), 0.0);
    // 1e4 m out a float holds positions to 2^-10 m (0.98 mm): the square's edges and the rays'
    // origins are that coarse, so edges may move by one float step.
    square_footprint(glm::dvec3(1e4, 1e4, 1e4), std::ldexp(1.0, -10));
}

TEST(CameraAnalyticImages, LatLongOfAConstantSkyIsUniform) {
    TestScene t(64, 32);
    t.scene.render.max_depth = 1;
    t.light("sky").set("radiance", glm::dvec3(0.7, 0.35, 0.2));
    t.scene.camera.type = "environment";
    t.scene.camera.position = {0.3, 1.7, -2};
    t.scene.camera.look_at = {1.3, 2.1, -1.5};  // tilted: the image's poles are not world up
    t.scene.camera.up = {0, 1, 0};
    const render::Film f = t.render(4);
    const auto& b = layer(f, "beauty");
    const float want[3] = {0.7f, 0.35f, 0.2f};
    int wrong = 0;
    for (size_t p = 0; p < b.size() / 3; ++p)
        for (int c = 0; c < 3; ++c)
            if (std::abs(b[3 * p + c] - want[c]) > 1e-6f * want[c]) ++wrong;
    EXPECT_EQ(wrong, 0) << "of " << b.size() << " pixel channels";
}

// Each lat-long pixel covers azimuth 2π/W and polar angle [θ0, θ1]: solid
// angle (2π/W)(cos θ0 − cos θ1). Σ L_p Ω_p over the image is the panel's
// solid angle; a pixel's samples are uniform in (φ, θ), not in solid angle,
// so partly covered pixels may be off by their sin θ variation (the bound
// added to 3 SE, as in test_cameras.cpp).
TEST(CameraAnalyticImages, LatLongPanelSubtendsTheRectanglesSolidAngle) {
    const int W = 480, H = 240;
    const double a = 0.5, d = 1.3;
    TestScene t(W, H);
    t.scene.render.max_depth = 1;
    ParamSet& lamp = t.material("lamp", "diffuse");
    lamp.set("emission", glm::dvec3(1.0));
    lamp.set("color", constant_texture(glm::dvec3(0)));
    const glm::dvec3 eye(0.2, -0.4, 0.9);
    const glm::dvec3 dir = glm::normalize(glm::dvec3(0.45, 0.55, -0.7));
    // quad() faces +Y: turn +Y onto -dir (the panel faces the eye), then place it at distance d.
    const glm::dvec3 from(0, 1, 0), to = -dir;
    const glm::dvec3 axis = glm::cross(from, to);
    const double angle = std::acos(glm::dot(from, to));
    const glm::dmat4 xf = glm::translate(glm::dmat4(1), eye + d * dir) * glm::rotate(glm::dmat4(1), angle, glm::normalize(axis));
    t.mesh(quad(float(a / 2)), "lamp", glm::mat4(xf));
    t.scene.camera.type = "environment";
    t.scene.camera.position = eye;
    t.scene.camera.look_at = eye + glm::dvec3(-1, 0.2, -0.3);  // tilted and turned
    t.scene.camera.up = {0, 1, 0};
    const render::Film f = t.render(16);
    const auto& b = layer(f, "beauty");
    const auto& var = layer(f, "variance");
    const double dphi = 2 * common::kPi / W, dth = common::kPi / H;
    double sum = 0, sum_var = 0, bound = 0;
    int lit = 0;
    for (int y = 0; y < H; ++y) {
        const double t0 = y * dth, t1 = (y + 1) * dth, omega = dphi * (std::cos(t0) - std::cos(t1));
        const double s_lo = std::min(std::sin(t0), std::sin(t1)), s_hi = std::max(std::sin(t0), std::sin(t1));
        for (int x = 0; x < W; ++x) {
            const size_t p = size_t(y * W + x);
            const double v = b[3 * p + 1];
            sum += omega * v;
            sum_var += omega * omega * var[3 * p + 1];
            if (v > 0 && v < 1) bound += omega * (s_hi - s_lo) / std::max(s_lo, 1e-9);
            lit += v > 0;
        }
    }
    const double exact = 4 * std::asin(a * a / (a * a + 4 * d * d));
    EXPECT_NEAR(sum, exact, 3 * std::sqrt(sum_var) + bound) << "se " << std::sqrt(sum_var) << " bound " << bound;
    EXPECT_LT(bound, 0.01 * exact);  // the bound is small next to what is measured
    EXPECT_GT(lit, 500);
}
