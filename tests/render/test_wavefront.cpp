// The wavefront path tracer (integrator.h) and what it is built from:
//   - a batch of paths gives every path the result it gets traced alone
//     (same radiance bits, rays, AOVs, sampler dimensions consumed), over
//     diffuse, coated, conductor, dielectric and emissive surfaces under
//     sun + sky, with inactive lanes left untouched;
//   - the batched sampler draws (sampler_batch.h) are the scalar draws bit
//     for bit, on the vector path and on the scalar fallback;
//   - Distribution1D::sample_bin is sample()'s bin, zero-probability bins included;
//   - shadow-ray packets (occluded_packet) answer as single rays do;
//   - ray origins are offset to the next floats exactly as std::nextafter does.
#include "render/sampling/distribution.h"
#include "render/frame_scene.h"
#include "render/integrator/integrator.h"
#include "render/perf/sampler_batch.h"
#include "render_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace snowfx;
using namespace snowfx::render;
using namespace snowfx::test;

namespace {

uint32_t bits(float v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    return b;
}

// Ground, a coated sphere, a gold sphere, an ice sphere and an emissive
// panel under sun + sky: every kind of vertex a path meets (delta lobes, MIS
// on the sun, sky and area light, Russian roulette past depth 2).
TestScene mixed_scene() {
    TestScene t(16, 16);
    t.scene.render.max_depth = 8;
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(0.6)));
    ParamSet& coated = t.material("coated", "coated_diffuse");
    coated.set("color", constant_texture(glm::dvec3(0.2, 0.4, 0.7)));
    coated.set("roughness", 0.3);
    t.material("gold", "conductor");
    t.material("ice", "dielectric").set("ior", 1.31);
    ParamSet& lamp = t.material("lamp", "diffuse");
    lamp.set("emission", glm::dvec3(4.0));
    t.mesh(quad(5), "ground", glm::mat4(1), 1);
    t.mesh(uv_sphere(0.5f, 32), "coated", glm::translate(glm::mat4(1), glm::vec3(-1.1f, 0.5f, 0)), 2);
    t.mesh(uv_sphere(0.5f, 32), "gold", glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)), 3);
    t.mesh(uv_sphere(0.5f, 32), "ice", glm::translate(glm::mat4(1), glm::vec3(1.1f, 0.5f, 0)), 4);
    t.mesh(quad(0.4f, false), "lamp", glm::translate(glm::mat4(1), glm::vec3(0, 2.0f, 0.5f)), 5);
    t.light("sun").set("elevation", 40.0);
    t.light("sky");
    return t;
}

}  // namespace

TEST(Wavefront, BatchGivesEachPathItsLoneResult) {
    const TestScene t = mixed_scene();
    const auto fs = build_frame_scene(t.scene, t.geometry);
    ASSERT_EQ(fs->lights.size(), 3u) << "sun, sky and the lamp's area light";
    constexpr int n = 256;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    std::vector<Ray> rays(n);
    bool active[n];
    std::vector<Sampler> batch_samplers, lone_samplers;
    for (int k = 0; k < n; ++k) {
        // Rays from a camera 4 m away, spread over the ground, the spheres and the sky.
        rays[k].o = {0, 1.2f, 4};
        rays[k].d = glm::normalize(glm::vec3(U(rng) * 3 - 1.5f, U(rng) * 1.6f - 1.4f, -4));
        active[k] = k % 7 != 3;
        batch_samplers.emplace_back(uint32_t(k), 3u, uint32_t(k % 4), 11);
        batch_samplers.back().skip(5);  // past the camera dimensions, as render_frame leaves them
    }
    lone_samplers = batch_samplers;
    std::vector<Sampler*> ptrs(n);
    for (int k = 0; k < n; ++k) ptrs[k] = &batch_samplers[size_t(k)];
    std::vector<PathResult> results(n);
    results[3].rays = 12345;  // an inactive lane: must stay as it is
    PathTracer tracer(*fs, t.scene.render.max_depth);
    // A tracer is reused across a tile's passes; camera rays one by one, then
    // as packets of 16 lanes (and the first hits' sun rays as packets): Embree
    // finds the same hits and occlusions either way.
    for (int pass = 0; pass < 4; ++pass) {
        const bool blocks = pass >= 2;
        int hits = 0, multi_bounce = 0;
        for (int k = 0; k < n; ++k) ptrs[k]->start_sample(uint32_t(pass)), ptrs[k]->skip(5);
        for (int k = 0; k < n; ++k) lone_samplers[size_t(k)].start_sample(uint32_t(pass)), lone_samplers[size_t(k)].skip(5);
        tracer.trace(n, rays.data(), active, ptrs.data(), blocks, results.data());
        for (int k = 0; k < n; ++k) {
            if (!active[k]) {
                EXPECT_EQ(batch_samplers[size_t(k)].dimension(), 5u) << "inactive lane " << k << " drew numbers";
                continue;
            }
            const PathResult lone = trace_path(*fs, rays[size_t(k)], lone_samplers[size_t(k)], t.scene.render.max_depth);
            const PathResult& b = results[size_t(k)];
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(bits(b.L[c]), bits(lone.L[c])) << "pass " << pass << " lane " << k << " channel " << c
                                                         << (blocks ? " (packets)" : "");
            ASSERT_EQ(b.rays, lone.rays) << "lane " << k;
            ASSERT_EQ(b.hit, lone.hit) << "lane " << k;
            ASSERT_EQ(bits(b.depth), bits(lone.depth)) << "lane " << k;
            ASSERT_EQ(b.object_id, lone.object_id) << "lane " << k;
            for (int c = 0; c < 3; ++c) {
                ASSERT_EQ(bits(b.albedo[c]), bits(lone.albedo[c])) << "lane " << k;
                ASSERT_EQ(bits(b.normal[c]), bits(lone.normal[c])) << "lane " << k;
            }
            ASSERT_EQ(batch_samplers[size_t(k)].dimension(), lone_samplers[size_t(k)].dimension()) << "lane " << k;
            hits += b.hit;
            multi_bounce += b.rays > 4;
        }
        EXPECT_EQ(results[3].rays, 12345u);
        // The batch exercised real paths: most rays hit, and some paths went
        // past the third vertex (where Russian roulette draws).
        EXPECT_GT(hits, n / 2);
        EXPECT_GE(multi_bounce, 10);
    }
}

TEST(Wavefront, BatchedDrawsAreTheScalarDraws) {
    std::mt19937_64 rng(3);
    constexpr int n = 203;  // not a multiple of 8: the scalar tail runs too
    for (bool scalar : {false, true}) {
        force_scalar_batch_draws(scalar);
        if (!scalar) std::printf("vector draws on this CPU: %s\n", batch_draws_vectorized() ? "yes" : "no");
        for (int round = 0; round < 50; ++round) {
            std::vector<Sampler> a, b;
            for (int k = 0; k < n; ++k) {
                a.emplace_back(uint32_t(rng()), uint32_t(rng()), uint32_t(rng() % 4096), rng());
                a.back().skip(uint32_t(rng() % 64));
            }
            b = a;
            std::vector<Sampler*> ptrs(n);
            for (int k = 0; k < n; ++k) ptrs[size_t(k)] = &a[size_t(k)];
            std::vector<float> u1(n);
            std::vector<glm::vec2> u2(n);
            draw_1d_2d(n, ptrs.data(), u1.data(), u2.data());
            for (int k = 0; k < n; ++k) {
                const float e1 = b[size_t(k)].get1d();
                const glm::vec2 e2 = b[size_t(k)].get2d();
                ASSERT_EQ(bits(u1[size_t(k)]), bits(e1)) << "lane " << k << (scalar ? " (scalar)" : "");
                ASSERT_EQ(bits(u2[size_t(k)].x), bits(e2.x)) << "lane " << k;
                ASSERT_EQ(bits(u2[size_t(k)].y), bits(e2.y)) << "lane " << k;
                ASSERT_EQ(a[size_t(k)].dimension(), b[size_t(k)].dimension());
            }
            // The 2D-only and 1D-only draws (camera filter, roulette) continue the same streams.
            draw_2d(n, ptrs.data(), u2.data());
            draw_1d(n, ptrs.data(), u1.data());
            for (int k = 0; k < n; ++k) {
                const glm::vec2 e2 = b[size_t(k)].get2d();
                const float e1 = b[size_t(k)].get1d();
                ASSERT_EQ(bits(u2[size_t(k)].x), bits(e2.x)) << "draw_2d lane " << k << (scalar ? " (scalar)" : "");
                ASSERT_EQ(bits(u2[size_t(k)].y), bits(e2.y)) << "draw_2d lane " << k;
                ASSERT_EQ(bits(u1[size_t(k)]), bits(e1)) << "draw_1d lane " << k << (scalar ? " (scalar)" : "");
                ASSERT_EQ(a[size_t(k)].dimension(), b[size_t(k)].dimension());
            }
        }
    }
    force_scalar_batch_draws(false);
}

TEST(Wavefront, SampleBinIsTheBinOfSample) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> U(0, 1);
    for (int size : {1, 2, 3, 5, 8, 9, 40}) {
        std::vector<float> f(static_cast<size_t>(size));
        for (float& v : f) v = U(rng) < 0.3f ? 0.0f : U(rng);  // zero bins: equal CDF steps
        f[0] = U(rng) + 0.1f;
        const Distribution1D d(f);
        for (int i = 0; i < 20000; ++i) {
            // Uniform numbers and exact CDF steps (where ties are decided).
            const float u = i % 2 ? U(rng) : float(i % size) / float(size);
            int offset;
            d.sample(u, nullptr, &offset);
            ASSERT_EQ(d.sample_bin(u), offset) << "size " << size << " u " << u;
            ASSERT_GT(d.value(offset), 0.0f) << "a zero-probability bin was chosen";
        }
    }
}

TEST(Wavefront, ShadowPacketsAnswerAsSingleRays) {
    const TestScene t = mixed_scene();
    const auto fs = build_frame_scene(t.scene, t.geometry);
    const RenderGeometry& geo = *fs->geometry;
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> U(0, 1);
    const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, 0.64f, 0.7f));
    int occluded = 0, lanes = 0;
    for (int packet = 0; packet < 2000; ++packet) {
        Ray rays[RenderGeometry::kPacket];
        bool active[RenderGeometry::kPacket], packet_occluded[RenderGeometry::kPacket];
        const glm::vec3 c(U(rng) * 4 - 2, 0.001f, U(rng) * 3 - 1.5f);
        for (int k = 0; k < RenderGeometry::kPacket; ++k) {
            // Points of a 10 cm patch of ground towards the sun; a few finite rays.
            rays[k].o = c + glm::vec3(0.1f * U(rng), 0, 0.1f * U(rng));
            rays[k].d = sun;
            if (k == 5) rays[k].tmax = 0.3f;
            active[k] = U(rng) > 0.15f;
        }
        geo.occluded_packet(rays, active, packet_occluded);
        for (int k = 0; k < RenderGeometry::kPacket; ++k) {
            if (!active[k]) {
                EXPECT_FALSE(packet_occluded[k]);
                continue;
            }
            ++lanes;
            ASSERT_EQ(packet_occluded[k], geo.occluded(rays[k])) << "packet " << packet << " lane " << k;
            occluded += packet_occluded[k];
        }
    }
    // Both answers occurred: the spheres shadow part of the ground.
    EXPECT_GT(occluded, lanes / 50);
    EXPECT_LT(occluded, lanes - lanes / 50);
}

TEST(Wavefront, RayOriginsStepToTheNextFloats) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> U(-1, 1);
    for (int i = 0; i < 100000; ++i) {
        SurfaceHit h;
        const float scale = std::pow(10.0f, float(i % 9) - 4);  // 0.1 mm to 10 km
        h.p = scale * glm::vec3(U(rng), U(rng), U(rng));
        if (i % 11 == 0) h.p.y = i % 22 ? 0.0f : -0.0f;  // signed zeros
        h.p_error = 1e-6f * scale * glm::abs(glm::vec3(U(rng), U(rng), U(rng)));
        h.ng = glm::normalize(glm::vec3(U(rng), U(rng), U(rng)));
        const glm::vec3 w(U(rng), U(rng), U(rng));
        // pbrt-v4's OffsetRayOrigin with std::nextafter, its sums spelled as
        // offset_ray_origin spells them (std::fma, left to right).
        const glm::vec3 n = h.ng, an = glm::abs(n);
        float d = std::fma(an.z, h.p_error.z, std::fma(an.y, h.p_error.y, an.x * h.p_error.x));
        if (std::fma(w.z, n.z, std::fma(w.y, n.y, w.x * n.x)) < 0) d = -d;
        glm::vec3 expected;
        for (int c = 0; c < 3; ++c) {
            expected[c] = std::fma(d, n[c], h.p[c]);
            if (d * n[c] > 0) expected[c] = std::nextafter(expected[c], INFINITY);
            else if (d * n[c] < 0) expected[c] = std::nextafter(expected[c], -INFINITY);
        }
        const glm::vec3 got = offset_ray_origin(h, w);
        for (int c = 0; c < 3; ++c) ASSERT_EQ(bits(got[c]), bits(expected[c])) << "case " << i << " axis " << c;
    }
}
