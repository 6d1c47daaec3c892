// A static mesh without vertex normals or uvs builds its hits on a short
// path of its own (flat_triangle_hit in embree_scene.cpp), whose roundings
// are spelled out to be those of the general path (triangle_hit_at): the
// renders must not change by a bit whichever path a mesh takes. Here the two
// paths meet the same triangles: the same records, once on a mesh without
// uvs (the short path) and once on a mesh with uvs (the general path, where
// uvs change only the hit's uv). Triangles of grain, object and building size,
// lying in each coordinate plane, a hair off it, turned at random, near the
// origin and 1e4 m from it; barycentrics across the triangle, its edges and
// corners included. Position, error bound and normals must agree bit for bit.
#include "render/geometry/embree_scene.h"
#include "scene/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace snowfx;
using namespace snowfx::render;

namespace {

bool same_bits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

glm::vec3 unit_normal(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

}  // namespace

TEST(FlatHit, AMeshWithoutNormalsOrUvsGetsTheGeneralPathsHitBitForBit) {
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<float> U(-1, 1);
    TriangleMesh plain, with_uvs;
    std::vector<HitTriangle> records;
    const float sizes[] = {1e-3f, 1.0f, 30.0f};
    const float offsets[] = {0.0f, 1e-6f, 0.37f, 1e4f, -1e4f};
    for (float size : sizes)
        for (float off : offsets)
            for (int plane = 0; plane < 4; ++plane)  // 0..2: in the plane x/y/z = off; 3: turned at random
                for (int k = 0; k < 16; ++k) {
                    glm::vec3 p[3];
                    for (auto& q : p) {
                        q = glm::vec3(off + size * U(rng), off + size * U(rng), off + size * U(rng));
                        if (plane < 3) q[plane] = off;
                    }
                    const uint32_t base = uint32_t(plain.positions.size());
                    for (auto& q : p) {
                        plain.positions.push_back(q);
                        with_uvs.positions.push_back(q);
                        with_uvs.uvs.push_back({U(rng), U(rng)});
                    }
                    for (uint32_t i = 0; i < 3; ++i) {
                        plain.indices.push_back(base + i);
                        with_uvs.indices.push_back(base + i);
                    }
                    HitTriangle t;
                    t.p0 = p[0], t.i0 = base, t.p1 = p[1], t.i1 = base + 1, t.p2 = p[2], t.i2 = base + 2;
                    t.ng = unit_normal(p[0], p[1], p[2]);
                    t.plane_error = triangle_plane_error(p[0], p[1], p[2]);
                    records.push_back(t);
                }
    RenderObject flat, general;
    flat.mesh = &plain;
    general.mesh = &with_uvs;
    flat.hit_triangles.assign(records.begin(), records.end());
    general.hit_triangles.assign(records.begin(), records.end());

    // Interior points and the edges and corners (u or v or 1 - u - v zero).
    std::vector<glm::vec2> uvs = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {0.5f, 0}, {0, 0.5f}, {1.0f / 3, 1.0f / 3}};
    std::uniform_real_distribution<float> W(0, 1);
    for (int k = 0; k < 9; ++k) {
        float u = W(rng), v = W(rng);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        uvs.push_back({u, v});
    }
    size_t checked = 0, differ = 0;
    for (uint32_t prim = 0; prim < records.size(); ++prim)
        for (const glm::vec2& b : uvs) {
            SurfaceHit a{}, g{};
            triangle_hit(flat, prim, b.x, b.y, &a);
            triangle_hit(general, prim, b.x, b.y, &g);
            ++checked;
            const bool ok = same_bits(a.p, g.p) && same_bits(a.p_error, g.p_error) && same_bits(a.ng, g.ng) &&
                            same_bits(a.ns, g.ns) && a.prim_id == g.prim_id && a.uv == b;
            if (!ok && differ++ < 5)
                ADD_FAILURE() << "triangle " << prim << " at (u, v) = (" << b.x << ", " << b.y << "): p ("
                              << a.p.x << ", " << a.p.y << ", " << a.p.z << ") vs (" << g.p.x << ", " << g.p.y << ", "
                              << g.p.z << "), p_error (" << a.p_error.x << ", " << a.p_error.y << ", " << a.p_error.z
                              << ") vs (" << g.p_error.x << ", " << g.p_error.y << ", " << g.p_error.z << ")";
        }
    EXPECT_EQ(differ, 0u) << "of " << checked << " hits";
    // The general path's uv is the interpolated one (so it really took that path).
    SurfaceHit g{};
    triangle_hit(general, 0, 0.25f, 0.25f, &g);
    const glm::vec2 expect = 0.5f * with_uvs.uvs[0] + 0.25f * with_uvs.uvs[1] + 0.25f * with_uvs.uvs[2];
    EXPECT_NEAR(g.uv.x, expect.x, 1e-6f);
    EXPECT_NEAR(g.uv.y, expect.y, 1e-6f);
}
