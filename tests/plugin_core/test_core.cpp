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

// Against the definition (first occurrence of each position kept, in input
// order, with its channel; 0 and -0 equal), on random positions drawn from a
// few values so that most are repeated.
TEST(CoreMesh, WeldKeepsFirstOccurrencesInOrder) {
    const float values[] = {0.0f, -0.0f, 1.5f, -2.25f, 1e-30f, 3e7f};
    TriMesh m;
    m.channels.resize(1);
    for (int i = 0; i < 3000; ++i) {
        Rng r(11, kStreamScatter, uint64_t(i));
        m.positions.push_back({values[r.next_u64() % 6], values[r.next_u64() % 6], values[r.next_u64() % 6]});
        m.channels[0].push_back(float(i));
    }
    for (uint32_t f = 0; f + 2 < m.positions.size(); f += 3) m.indices.insert(m.indices.end(), {f, f + 1, f + 2});
    const TriMesh in = m;
    weld_exact(m);
    std::vector<uint32_t> first, remap(in.positions.size());
    for (size_t i = 0; i < in.positions.size(); ++i) {
        size_t k = 0;
        while (k < first.size() && !(in.positions[first[k]] == in.positions[i])) ++k;
        if (k == first.size()) first.push_back(uint32_t(i));
        remap[i] = uint32_t(k);
    }
    ASSERT_EQ(m.positions.size(), first.size());
    EXPECT_LT(first.size(), 217u) << "at most 6^3 distinct positions (0 = -0)";
    for (size_t k = 0; k < first.size(); ++k) {
        EXPECT_EQ(m.positions[k], in.positions[first[k]]);
        EXPECT_EQ(m.channels[0][k], in.channels[0][first[k]]);
    }
    std::vector<uint32_t> ix;
    for (size_t f = 0; f + 2 < in.indices.size(); f += 3) {
        const uint32_t a = remap[in.indices[f]], b = remap[in.indices[f + 1]], c = remap[in.indices[f + 2]];
        if (a != b && b != c && a != c) ix.insert(ix.end(), {a, b, c});
    }
    EXPECT_EQ(m.indices, ix);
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

// Fans of rays traced as packets answer as occluded() does ray by ray: fans
// of 1 to 25 rays (whole and partial packets), some inactive, in cones of
// every width from points under a field of small tilted plates, at the
// origin and 1 km from it.
TEST(CoreRays, FanMatchesSingleRays) {
    for (glm::vec3 o : {glm::vec3(0), glm::vec3(812.3f, 35.0f, -640.7f)}) {
        RayScene s;
        std::vector<glm::vec3> p;
        std::vector<uint32_t> ix;
        for (int i = 0; i < 400; ++i) {
            Rng r(3, kStreamScatter, uint64_t(i));
            const glm::vec3 c = o + glm::vec3(r.uniform() * 4 - 2, 0.5f + r.uniform(), r.uniform() * 4 - 2);
            const uint32_t b = uint32_t(p.size());
            p.insert(p.end(), {c, c + glm::vec3(0.1f, 0.05f * r.uniform(), 0), c + glm::vec3(0, 0.05f * r.uniform(), 0.1f)});
            ix.insert(ix.end(), {b, b + 1, b + 2});
        }
        s.add_mesh(p, ix);
        s.commit();
        size_t blocked_total = 0, open_total = 0;
        for (int q = 0; q < 300; ++q) {
            Rng r(5, kStreamScatter, uint64_t(q));
            const glm::vec3 origin = o + glm::vec3(r.uniform() * 3 - 1.5f, 0, r.uniform() * 3 - 1.5f);
            const size_t n = 1 + size_t(q % 25);
            const float spread = 0.05f + 1.5f * r.uniform();
            std::vector<glm::vec3> dirs(n);
            std::vector<uint8_t> active(n), blocked(n, 7);
            for (size_t k = 0; k < n; ++k) {
                const float a = spread * r.uniform(), phi = 6.2831853f * r.uniform();
                dirs[k] = glm::vec3(std::sin(a) * std::cos(phi), std::cos(a), std::sin(a) * std::sin(phi));
                active[k] = r.uniform() < 0.8f;
            }
            s.occluded_fan(origin, dirs.data(), active.data(), n, 0.0f, 1e30f, blocked.data());
            for (size_t k = 0; k < n; ++k) {
                const bool one = active[k] && s.occluded(origin, dirs[k], 0.0f, 1e30f);
                ASSERT_EQ(bool(blocked[k]), one) << "fan " << q << " ray " << k;
                blocked_total += one, open_total += active[k] && !one;
            }
        }
        EXPECT_GT(blocked_total, 100u) << "the plates block some rays";
        EXPECT_GT(open_total, 100u) << "and leave others open";
    }
}
