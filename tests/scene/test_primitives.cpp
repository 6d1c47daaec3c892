#include "scene/param_reader.h"
#include "scene/primitives.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace snowfx;

namespace {
// Closed, consistently wound meshes enclose a positive volume: the sum of
// signed tetrahedra (divergence theorem) equals the analytic volume.
double signed_volume(const TriangleMesh& m) {
    double v = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        glm::dvec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        v += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return v;
}
ParamSet params(const std::string& kind, std::initializer_list<std::pair<const char*, ParamSet::Value>> values) {
    ParamSet p = default_params(*primitive_params(kind));
    for (auto& [k, v] : values) p.set(k, v);
    return p;
}
}  // namespace

TEST(Primitives, BoxIsClosedWithOutwardNormals) {
    TriangleMesh m = make_primitive("box", params("box", {{"size", glm::dvec3(1, 2, 3)}}));
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_NEAR(signed_volume(m), 6.0, 1e-5);
    for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_GT(glm::dot(m.normals[i], m.positions[i]), 0);
}

TEST(Primitives, SphereAndCylinderVolumesConverge) {
    const double pi = snowfx::common::kPi;
    TriangleMesh s = make_primitive("sphere", params("sphere", {{"radius", 2.0}, {"segments", int64_t(256)}, {"rings", int64_t(128)}}));
    EXPECT_NEAR(signed_volume(s), 4.0 / 3.0 * pi * 8, 4.0 / 3.0 * pi * 8 * 1e-3);
    TriangleMesh c = make_primitive("cylinder", params("cylinder", {{"radius", 1.0}, {"height", 2.0}, {"segments", int64_t(512)}}));
    EXPECT_NEAR(signed_volume(c), pi * 2, pi * 2 * 1e-4);
    // A 4-sided cone (top_scale 0) is a pyramid: base area 2 r^2, volume base*h/3.
    TriangleMesh p = make_primitive("cylinder", params("cylinder", {{"radius", 1.0}, {"height", 3.0}, {"top_scale", 0.0},
                                                                    {"segments", int64_t(4)}, {"smooth", false}}));
    EXPECT_NEAR(signed_volume(p), 2.0 * 3.0 / 3.0, 1e-5);
}

TEST(Primitives, PlaneFacesUp) {
    TriangleMesh m = make_primitive("plane", params("plane", {{"segments", int64_t(3)}}));
    EXPECT_EQ(m.triangle_count(), 18u);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        EXPECT_GT(glm::cross(b - a, c - a).y, 0);
    }
}

TEST(Primitives, TerrainIsDeterministicAndColourIndependentOfHeight) {
    auto p = params("terrain", {{"resolution", int64_t(64)}, {"height", 2.0}, {"seed", int64_t(5)}});
    TriangleMesh a = make_primitive("terrain", p), b = make_primitive("terrain", p);
    ASSERT_EQ(a.positions.size(), 65u * 65u);
    EXPECT_EQ(a.positions, b.positions);
    double lo = 1e9, hi = -1e9;
    for (auto& v : a.positions) lo = std::min(lo, double(v.y)), hi = std::max(hi, double(v.y));
    EXPECT_GT(hi - lo, 0.2);  // actually has relief
    EXPECT_LT(hi, 2.0 + 1e-6);
    EXPECT_GT(lo, -2.0 - 1e-6);
    const VertexAttribute* c = a.attribute("color");
    ASSERT_NE(c, nullptr);
    // Colour comes from separate octaves: its correlation with height is weak.
    size_t n = a.positions.size();
    double mh = 0, mc = 0;
    for (size_t i = 0; i < n; ++i) mh += a.positions[i].y, mc += c->data[3 * i];
    mh /= n, mc /= n;
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < n; ++i) {
        double dx = a.positions[i].y - mh, dy = c->data[3 * i] - mc;
        sxy += dx * dy, sxx += dx * dx, syy += dy * dy;
    }
    EXPECT_LT(std::fabs(sxy / std::sqrt(sxx * syy)), 0.5);
    // A different seed gives a different surface.
    p.set("seed", int64_t(6));
    EXPECT_NE(make_primitive("terrain", p).positions, a.positions);
}

