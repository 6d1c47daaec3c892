// Shared plugin helpers: mesh refinement and topology checks, random numbers, noise, rays.
#include "core/mesh.h"
#include "core/noise.h"
#include "core/ray_scene.h"
#include "core/rng.h"

#include <gtest/gtest.h>

using namespace snowfx::plugin::core;

namespace {
TriMesh cube() {
    TriMesh m;
    for (int k = 0; k < 8; ++k) m.positions.push_back({float(k & 1), float((k >> 1) & 1), float((k >> 2) & 1)});
    m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    return m;
}
}  // namespace

TEST(CoreMesh, CubeIsClosedAndHasUnitVolume) {
    TriMesh m = cube();
    auto r = check_closed_mesh(m.positions, m.indices);
    EXPECT_TRUE(r.manifold() && r.oriented());
    EXPECT_NEAR(r.volume, 1.0, 1e-12);
}

TEST(CoreMesh, ChecksDetectHolesAndFlips) {
    TriMesh m = cube();
    m.indices.resize(m.indices.size() - 3);
    EXPECT_EQ(check_closed_mesh(m.positions, m.indices).boundary_edges, 3u);
    m = cube();
    std::swap(m.indices[1], m.indices[2]);
    EXPECT_GT(check_closed_mesh(m.positions, m.indices).misoriented_edges, 0u);
}

TEST(CoreMesh, SubdivisionBoundsEdgesAndKeepsTheSurfaceClosed) {
    TriMesh m = cube();
    m.channels.push_back(std::vector<float>(8, 0.0f));
    m.channels[0][7] = 1.0f;
    subdivide_to_edge_length(m, 0.1f, 1000000);
    for (size_t f = 0; f < m.indices.size(); f += 3)
        for (int e = 0; e < 3; ++e)
            EXPECT_LE(glm::length(m.positions[m.indices[f + e]] - m.positions[m.indices[f + (e + 1) % 3]]), 0.1f + 1e-6f);
    auto r = check_closed_mesh(m.positions, m.indices);
    EXPECT_TRUE(r.manifold()) << r.boundary_edges << " " << r.nonmanifold_vertices;
    EXPECT_TRUE(r.oriented());
    EXPECT_NEAR(r.volume, 1.0, 1e-5);
    ASSERT_EQ(m.channels[0].size(), m.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
        glm::vec3 p = m.positions[v];
        if (p.x < 0.5f || p.y < 0.5f || p.z < 0.5f) continue;
        EXPECT_GE(m.channels[0][v], 0.0f);  // interpolated, within the corner values
        EXPECT_LE(m.channels[0][v], 1.0f);
    }
}

TEST(CoreMesh, WeldMergesIdenticalPositions) {
    TriMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    m.indices = {0, 1, 2, 3, 5, 4};
    weld_exact(m);
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(check_closed_mesh(m.positions, m.indices).boundary_edges, 4u);
}

TEST(CoreRng, CounterBasedAndUniform) {
    Rng a(7, kStreamScatter, 123), b(7, kStreamScatter, 123), c(7, kStreamScatter, 124);
    EXPECT_EQ(a.next_u64(), b.next_u64());
    EXPECT_NE(Rng(7, kStreamScatter, 123).next_u64(), c.next_u64());
    // Mean of N uniforms: 0.5 within 5 standard errors (sigma = 1/sqrt(12 N)).
    const int n = 100000;
    double s = 0;
    for (int i = 0; i < n; ++i) s += Rng(1, 2, i).uniform();
    EXPECT_NEAR(s / n, 0.5, 5.0 / std::sqrt(12.0 * n));
}

TEST(CoreNoise, DeterministicBoundedAndSeeded) {
    float lo = 1e9f, hi = -1e9f, wmax = 0;
    for (int i = 0; i < 5000; ++i) {
        glm::vec3 p(i * 0.173f, i * 0.0711f, i * 0.031f);
        float v = fbm(p, 3);
        EXPECT_EQ(v, fbm(p, 3));
        lo = std::min(lo, v), hi = std::max(hi, v);
        float w = worley(p, 3);
        EXPECT_GE(w, 0.0f);
        wmax = std::max(wmax, w);
    }
    EXPECT_GE(lo, -1.5f);
    EXPECT_LE(hi, 1.5f);
    EXPECT_LT(lo, -0.2f);
    EXPECT_GT(hi, 0.2f);
    EXPECT_LE(wmax, std::sqrt(3.0f) * 1.5f);
    EXPECT_NE(perlin({0.3f, 0.4f, 0.5f}, 1), perlin({0.3f, 0.4f, 0.5f}, 2));
    EXPECT_FLOAT_EQ(perlin({1, 2, 3}, 5), 0.0f) << "Perlin noise vanishes on the lattice";
}

TEST(CoreRays, OccludedAndIntersect) {
    RayScene s;
    TriMesh m = cube();
    s.add_mesh(m.positions, m.indices);
    s.commit();
    EXPECT_TRUE(s.occluded({0.5f, -1, 0.5f}, {0, 1, 0}, 0, 10));
    EXPECT_FALSE(s.occluded({2, -1, 0.5f}, {0, 1, 0}, 0, 10));
    auto h = s.intersect({0.5f, -1, 0.5f}, {0, 1, 0}, 0, 10);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 1.0f, 1e-5f);
    EXPECT_FALSE(s.occluded({0.5f, -1, 0.5f}, {0, 1, 0}, 0, 0.5f)) << "tfar respected";
}
