// Attribute textures: a per-vertex "color" on a quad, interpolated over each
// hit triangle, renders (as a diffuse albedo under a constant sky) the
// interpolated colour; a mesh without the attribute renders the fallback.
#include "render_fixture.h"

using namespace snowfx;
using namespace snowfx::test;

namespace {

// Affine colour field over the quad: both triangles interpolate the same
// function, so the mean over a pixel is its value at the pixel's centre.
glm::dvec3 field(double x, double z) { return {0.2 + 0.3 * (x + 1) / 2, 0.2 + 0.5 * (z + 1) / 2, 0.4 + 0.2 * x * 0.5}; }

// Camera 2 m above the quad (half size 1), looking straight down; image right = +x, up = -z.
TestScene quad_scene(bool with_attribute) {
    TestScene t(24, 24);
    t.scene.camera.position = {0, 2, 0};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.5;
    TextureDesc tex;
    tex.kind = "attribute";
    tex.attribute = "color";
    tex.value = glm::dvec3(0.3, 0.6, 0.9);  // fallback
    t.material("ground", "diffuse").set("color", tex);
    auto m = quad(1);
    if (with_attribute) {
        VertexAttribute a{"color", 3, {}};
        for (const glm::vec3& p : m->positions) {
            const glm::dvec3 c = field(p.x, p.z);
            a.data.insert(a.data.end(), {float(c.x), float(c.y), float(c.z)});
        }
        m->attributes.push_back(VertexAttribute{"snow_depth", 1, {1, 1, 1, 1}});  // not the one asked for
        m->attributes.push_back(a);
    }
    t.mesh(m, "ground");
    t.light("sky").set("radiance", glm::dvec3(1.0));
    return t;
}

// Fraction of pixels (all channels) within 4 standard errors of expected(x, z).
template <class F>
double fraction_within_field(const render::Film& f, const TestScene& t, F expected) {
    const auto& b = layer(f, "beauty");
    const auto& v = layer(f, "variance");
    const double tan_half = std::tan(t.scene.camera.fov / 2), h = t.scene.camera.position.y;
    size_t ok = 0, n = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const double sx = (2 * (x + 0.5) / f.width - 1) * tan_half, sy = (1 - 2 * (y + 0.5) / f.height) * tan_half;
            const glm::dvec3 e = expected(h * sx, -h * sy);
            const size_t p = size_t(y) * f.width + x;
            for (int c = 0; c < 3; ++c, ++n)
                if (std::abs(b[3 * p + c] - e[c]) <= 4 * std::sqrt(v[3 * p + c]) + 1e-6) ++ok;
        }
    return double(ok) / n;
}

}  // namespace

TEST(AttributeTexture, PerVertexColourIsInterpolatedOverTheHitTriangle) {
    TestScene t = quad_scene(true);
    const render::Film f = t.render(16);
    EXPECT_EQ(f.nan_samples, 0u);
    // The variance must be non-zero for the test to mean anything.
    ASSERT_GT(image_stat(f, 0).se, 0);
    EXPECT_GE(fraction_within_field(f, t, field), 0.9975);
    // The fallback colour is far from the field: a texture ignoring the mesh would fail.
    EXPECT_LT(fraction_within_field(f, t, [](double, double) { return glm::dvec3(0.3, 0.6, 0.9); }), 0.5);
}

TEST(AttributeTexture, MeshWithoutTheAttributeRendersTheFallback) {
    TestScene t = quad_scene(false);
    const render::Film f = t.render(16);
    ASSERT_GT(image_stat(f, 0).se, 0);
    EXPECT_GE(fraction_within_field(f, t, [](double, double) { return glm::dvec3(0.3, 0.6, 0.9); }), 0.9975);
}
