// Emitters: births lie on the shape and are uniform over it; particles are
// born there.
#include "accumulation/emitter.h"
#include "accumulation/particles.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::plugin::accumulation::test;

namespace {
constexpr int kSamples = 20000;
}

TEST(Emitter, APointEmitsFromThePoint) {
    const glm::dvec3 c(1e4, 3.0, -2.5e3);
    const Emitter e = Emitter::box(c, c);
    for (int n = 0; n < 100; ++n) {
        StreamRng rng(1, uint64_t(n), 0);
        EXPECT_EQ(e.sample(rng), c);
    }
}

TEST(Emitter, ADiscIsUniformOverItsArea) {
    const glm::dvec3 c(-3.0, 2.0, 7.0);
    const double radius = 0.4;
    const Emitter e = Emitter::disc(c, radius);
    double r2 = 0, mx = 0, mz = 0;
    for (int n = 0; n < kSamples; ++n) {
        StreamRng rng(2, uint64_t(n), 0);
        const glm::dvec3 p = e.sample(rng);
        ASSERT_EQ(p.y, c.y);
        const double q = (p.x - c.x) * (p.x - c.x) + (p.z - c.z) * (p.z - c.z);
        ASSERT_LE(q, radius * radius * (1 + 1e-12));
        r2 += q; mx += p.x - c.x; mz += p.z - c.z;
    }
    // Uniform over the area: r^2 is uniform on [0, R^2] (mean R^2/2, sd R^2/sqrt(12)).
    const double se = radius * radius / std::sqrt(12.0 * kSamples);
    EXPECT_NEAR(r2 / kSamples, 0.5 * radius * radius, 4 * se);
    EXPECT_NEAR(mx / kSamples, 0.0, 4 * radius * 0.5 / std::sqrt(double(kSamples)));
    EXPECT_NEAR(mz / kSamples, 0.0, 4 * radius * 0.5 / std::sqrt(double(kSamples)));
}

TEST(Emitter, ARectangleIsUniformOverItsArea) {
    const glm::dvec3 lo(2.0, 4.0, -1.0), hi(3.0, 4.0, 1.0);  // 1 m along x, 2 m along z
    const Emitter e = Emitter::box(lo, hi);
    double mx = 0, mz = 0, in_quarter = 0;
    for (int n = 0; n < kSamples; ++n) {
        StreamRng rng(3, uint64_t(n), 0);
        const glm::dvec3 p = e.sample(rng);
        ASSERT_EQ(p.y, 4.0);
        ASSERT_TRUE(p.x >= lo.x && p.x <= hi.x && p.z >= lo.z && p.z <= hi.z);
        mx += p.x; mz += p.z;
        in_quarter += p.x < 2.5 && p.z < 0.0;
    }
    EXPECT_NEAR(mx / kSamples, 2.5, 4 / std::sqrt(12.0 * kSamples));
    EXPECT_NEAR(mz / kSamples, 0.0, 4 * 2 / std::sqrt(12.0 * kSamples));
    EXPECT_NEAR(in_quarter / kSamples, 0.25, 4 * std::sqrt(0.25 * 0.75 / kSamples));
}

TEST(Emitter, AMeshEmitsFromItsSurfaceByArea) {
    // Two triangles, areas 1 : 3, one tilted (not horizontal), far from the origin.
    const glm::dvec3 o(500.0, 10.0, 500.0);
    const std::vector<glm::dvec3> tri{o, o + glm::dvec3(1, 0, 0), o + glm::dvec3(0, 0, 2),
                                      o + glm::dvec3(5, 0, 0), o + glm::dvec3(8, 0, 0), o + glm::dvec3(5, 2, 0)};
    const Emitter e = Emitter::mesh(tri);
    int first = 0;
    for (int n = 0; n < kSamples; ++n) {
        StreamRng rng(4, uint64_t(n), 0);
        const glm::dvec3 p = e.sample(rng) - o;
        const bool a = std::fabs(p.y) < 1e-9 && p.x >= -1e-9 && p.z >= -1e-9 && p.x + 0.5 * p.z <= 1 + 1e-9;
        const bool b = std::fabs(p.z) < 1e-9 && p.y >= -1e-9 && p.x >= 5 - 1e-9 && (p.x - 5) + 1.5 * p.y <= 3 + 1e-9;
        ASSERT_TRUE(a || b) << "not on the mesh: " << p.x << " " << p.y << " " << p.z;
        first += a;
    }
    EXPECT_NEAR(double(first) / kSamples, 0.25, 4 * std::sqrt(0.25 * 0.75 / kSamples));
    EXPECT_THROW(Emitter::mesh({o, o, o}), std::invalid_argument);
}

TEST(Emitter, ParticlesAreBornOnTheEmitter) {
    // After the first step, every birth is on the disc (still air: the
    // velocity at birth is the terminal fall).
    Heightfield f = flat_field(32, 0.1, 0.0);
    ParticleSettings p;
    p.pool = 500;
    p.flurry = 0.1;
    p.quanta_per_second = 1e5;
    p.emitter = Emitter::disc({0.3, 1.0, -0.2}, 0.25);
    p.prewarm_y0 = 0.0;
    ParticleSystem ps(p, 5);
    const WindField calm(WindSettings{}, 5);
    int born = 0;
    for (uint64_t s = 0; s < 120; ++s) {
        std::vector<uint8_t> was = ps.pool().alive;
        ps.step(s, 1.0 / 48, calm, f);
        for (size_t i = 0; i < ps.pool().size(); ++i)
            if (!was[i] && ps.pool().alive[i] && s > 0) {
                const glm::vec3 q = ps.pool().pos[i];
                ASSERT_FLOAT_EQ(q.y, 1.0f);
                ASSERT_LE(std::hypot(q.x - 0.3f, q.z + 0.2f), 0.25f + 1e-6f);
                ++born;
            }
    }
    EXPECT_GT(born, 500) << "particles were not reborn";
    EXPECT_GT(f.total_snow(), 0);
}
