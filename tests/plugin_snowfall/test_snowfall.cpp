// Snowfall: instance counts, prototype choice (χ²), scales, determinism by
// frame, streaks = velocity × shutter, memory per instance.
#include "abi/generator.h"
#include "snowfall/snowfall_generator.h"
#include "snowfall/snowfall_motion.h"
#include "snowfall_run.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace snowfx::plugin;
using snowfall::SnowfallMotion;
using snowfall::SnowfallSettings;

namespace {

// The generator's runs; seed 9 unless a test says otherwise.
struct SnowRun : test::SnowfallRun {
    Output run(uint64_t seed = 9) { return SnowfallRun::run(seed); }
};

// Small, fast prototypes: the tests are about the particles.
// The original uniform model (scale and fall speed ranges); the physical
// model has its own tests (test_snowfall_physics.cpp).
SnowRun small_run(int count, int radius = 20, int budget = 500) {
    SnowRun r;
    r.set_enum("size_model", "uniform");
    r.set("count", count);
    r.set("radius", radius);
    r.set("triangle_budget", budget);
    return r;
}

double stat(const Output& o, const std::string& name) {
    for (auto& s : o.stats)
        if (s.name == name) return s.value;
    throw std::runtime_error("missing stat " + name);
}

glm::dvec3 translation(const OutInstances& in, size_t i, int sample) {
    const float* m = &in.transforms[(i * in.motion_steps + sample) * 12];
    return {m[9], m[10], m[11]};
}

}  // namespace

TEST(Snowfall, CountsPrototypesAndScales) {
    SnowRun r = small_run(60000);
    r.set("scale_min", 0.25);
    r.set("scale_max", 0.35);
    Output out = r.run();
    ASSERT_EQ(out.prototypes.size(), 6u);
    ASSERT_EQ(out.instances.size(), 1u);
    const OutInstances& in = out.instances[0];
    ASSERT_EQ(in.prototype_ids.size(), 60000u);
    ASSERT_EQ(in.motion_steps, 2u);
    ASSERT_EQ(in.transforms.size(), 60000u * 2 * 12);
    // χ² of the prototype ids against uniform, 5 degrees of freedom:
    // P(χ² > 20.5) = 0.001.
    std::vector<double> n(6, 0);
    for (uint32_t id : in.prototype_ids) {
        ASSERT_LT(id, 6u);
        ++n[id];
    }
    double chi2 = 0;
    for (double k : n) chi2 += (k - 10000) * (k - 10000) / 10000;
    EXPECT_LT(chi2, 20.5);
    // Scale = length of each rotation column; all three equal, inside the range,
    // and spread over it.
    double lo = 1e9, hi = 0;
    for (size_t i = 0; i < in.prototype_ids.size(); ++i)
        for (int k = 0; k < 2; ++k) {
            const float* m = &in.transforms[(i * 2 + k) * 12];
            const double s0 = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
            const double s2 = std::sqrt(m[6] * m[6] + m[7] * m[7] + m[8] * m[8]);
            ASSERT_NEAR(s0, s2, 1e-5);
            lo = std::min(lo, s0);
            hi = std::max(hi, s0);
        }
    EXPECT_GE(lo, 0.25 - 1e-6);
    EXPECT_LE(hi, 0.35 + 1e-6);
    EXPECT_LT(lo, 0.251);
    EXPECT_GT(hi, 0.349);
    // Particles stay inside the periodic box at shutter open.
    for (size_t i = 0; i < in.prototype_ids.size(); ++i) {
        const glm::dvec3 x = translation(in, i, 0);
        ASSERT_TRUE(x.x >= -2 - 1e-4 && x.x <= 2 + 1e-4 && x.y >= -1e-4 && x.y <= 4 + 1e-4 && x.z >= -2 - 1e-4 && x.z <= 2 + 1e-4);
    }
}

TEST(Snowfall, SingleSystemUsesOnePrototype) {
    SnowRun r = small_run(1000);
    r.set_enum("system", "single");
    Output out = r.run();
    ASSERT_EQ(out.prototypes.size(), 1u);
    for (uint32_t id : out.instances[0].prototype_ids) EXPECT_EQ(id, 0u);
}

// A frame computed alone equals the same frame computed after others.
TEST(Snowfall, FrameAloneEqualsFrameInSequence) {
    SnowRun r = small_run(5000);
    r.set3("wind", 1.0, 0, 0.5);
    r.set("gust", 0.5);
    r.time = 10.0 / 24;
    const Output alone = r.run();
    for (int f = 0; f <= 10; ++f) {
        r.time = f / 24.0;
        const Output seq = r.run();
        if (f == 10) {
            EXPECT_EQ(seq.instances[0].transforms, alone.instances[0].transforms);
            EXPECT_EQ(seq.instances[0].prototype_ids, alone.instances[0].prototype_ids);
        }
    }
    r.time = 11.0 / 24;
    EXPECT_NE(r.run().instances[0].transforms, alone.instances[0].transforms);
}

// Without flutter and gusts the velocity is constant: the displacement
// between the two motion samples is exactly velocity × shutter.
TEST(Snowfall, StreakIsVelocityTimesShutter) {
    SnowRun r = small_run(2000);
    r.set("flutter_amplitude", 0);
    r.set3("wind", 0.8, 0, -0.3);
    r.shutter = 0.02;
    r.time = 3.0;
    const Output out = r.run();
    const OutInstances& in = out.instances[0];
    double vy_min = 1e9, vy_max = -1e9;
    for (size_t i = 0; i < in.prototype_ids.size(); ++i) {
        const glm::dvec3 d = (translation(in, i, 1) - translation(in, i, 0)) / r.shutter;
        // Float positions of a few metres: ~5e-7 m round-off over 0.02 s.
        ASSERT_NEAR(d.x, 0.8, 1e-4);
        ASSERT_NEAR(d.z, -0.3, 1e-4);
        vy_min = std::min(vy_min, d.y);
        vy_max = std::max(vy_max, d.y);
    }
    // Single crystals: terminal velocity 0.3–0.5 m/s.
    EXPECT_GE(-vy_max, 0.3 - 1e-4);
    EXPECT_LE(-vy_min, 0.5 + 1e-4);
    EXPECT_LT(-vy_max, 0.31);
    EXPECT_GT(-vy_min, 0.49);
}

// With flutter and gusts: the streak equals the closed-form velocity
// integrated over the shutter (midpoint rule error ≤ max|a'|·T³/24).
TEST(Snowfall, StreakFollowsClosedFormVelocity) {
    SnowfallSettings s;
    s.count = 500;
    s.wind = {1, 0, 0};
    s.gust = 1.0;
    s.gust_period = 2.0;
    s.flutter_amplitude = 0.02;
    s.flutter_frequency = 1.5;
    const SnowfallMotion m(s);
    const double T = 1.0 / 48;
    // |v''| ≤ flutter A·ω_f³ (ω_f up to 1.3 × 2π·1.5 Hz) + gust Ω² (gain ≤ 1).
    const double wf = 1.3 * 2 * snowfx::common::kPi * 1.5, W = 2 * snowfx::common::kPi / 2.0;
    const double bound = (0.02 * wf * wf * wf + 1.0 * W * W) * T * T * T / 24;
    for (uint64_t id = 0; id < 500; ++id) {
        const auto p = m.particle(id);
        const auto a = m.state(p, 2.0), b = m.state(p, 2.0 + T), mid = m.state(p, 2.0 + T / 2);
        const glm::dvec3 d = b.position - a.position;
        EXPECT_LT(glm::length(d - mid.velocity * T), bound);
        // And velocity is the derivative of position (central difference).
        const double h = 1e-5;
        const glm::dvec3 fd = (m.state(p, 2.0 + h).position - m.state(p, 2.0 - h).position) / (2 * h);
        EXPECT_LT(glm::length(fd - a.velocity), 1e-5);
    }
}

// Drag towards the air: a flake's mean horizontal velocity is the wind, its
// gust response is damped by 1/√(1+(Ωτ)²) with τ = v_t / g.
TEST(Snowfall, DragFollowsWindAndDampsGusts) {
    SnowfallSettings s;
    s.count = 1;
    s.wind = {2, 0, 0};
    s.gust = 1.0;
    s.gust_period = 0.5;
    s.flutter_amplitude = 0;
    s.fall_speed_min = s.fall_speed_max = 2.0;  // τ = 0.204 s, Ωτ = 2.56
    const SnowfallMotion m(s);
    const auto p = m.particle(0);
    double vmax = -1e9, vmin = 1e9, mean = 0;
    const int n = 1000;
    for (int i = 0; i < n; ++i) {
        const double vx = m.state(p, 10 + 0.5 * i / n).velocity.x;
        vmax = std::max(vmax, vx);
        vmin = std::min(vmin, vx);
        mean += vx / n;
    }
    const double omega_tau = 2 * snowfx::common::kPi / 0.5 * (2.0 / 9.81);
    EXPECT_NEAR(mean, 2.0, 1e-3);
    EXPECT_NEAR(0.5 * (vmax - vmin), 1.0 / std::sqrt(1 + omega_tau * omega_tau), 1e-3);
}

TEST(Snowfall, RateModeBirthsAndFloor) {
    SnowRun r = small_run(0);
    r.set_enum("mode", "rate");
    r.set("rate", 1000);
    r.set_enum("fall", "aggregates");
    r.time = 5.0;
    const Output out = r.run();
    // Steady state: rate × mean lifetime = 1000 × height × E[1/v], v ~ U(1, 2):
    // E[1/v] = ln 2; count is a sum of independent Bernoulli births, so within
    // a few √N of 1000·4·ln2 = 2773.
    const double expected = 1000 * 4 * std::log(2.0);
    const double n = double(out.instances[0].prototype_ids.size());
    EXPECT_NEAR(n, expected, 5 * std::sqrt(expected));
    for (size_t i = 0; i < out.instances[0].prototype_ids.size(); ++i) {
        const glm::dvec3 x = translation(out.instances[0], i, 0);
        ASSERT_GE(x.y, -1e-4);
        ASSERT_LE(x.y, 4 + 1e-4);
    }
}

// Memory grows per instance, not per triangle: 4 B of prototype id plus
// 2 motion samples × 12 floats = 100 B per instance whatever the prototypes'
// triangle counts, and the prototypes are emitted once.
TEST(Snowfall, BytesPerInstanceBounded) {
    for (int budget : {500, 4000}) {
        SnowRun r = small_run(20000, 40, budget);
        const Output out = r.run();
        EXPECT_LE(stat(out, "bytes_per_instance"), 4.0 + 2 * 12 * 4.0);
        EXPECT_EQ(stat(out, "instance_count"), 20000);
        EXPECT_EQ(out.prototypes.size(), 6u);
        EXPECT_LE(stat(out, "prototype_triangles"), 6.0 * budget);
    }
}

// Prototypes are kept between frames; any change of a flake parameter must
// regrow them (and a tiny one too).
TEST(Snowfall, PrototypeCacheFollowsFlakeParameters) {
    SnowRun a = small_run(10);
    a.set("gamma", 0.001);
    SnowRun b = small_run(10);
    b.set("gamma", 0.0010000001);
    const Output oa = a.run(), ob = b.run(), oa2 = a.run();
    EXPECT_EQ(oa.prototypes[0].positions, oa2.prototypes[0].positions);
    bool differs = false;
    for (size_t k = 0; k < oa.prototypes.size(); ++k) differs |= oa.prototypes[k].positions != ob.prototypes[k].positions;
    EXPECT_TRUE(differs) << "stale prototypes after a gamma change";
}

TEST(Snowfall, RegisteredAsAnimated) {
    snowfall::make_snowfall();
    const Generator* g = find_generator("snowfall");
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->flags & SNOWFX_GENERATOR_ANIMATED, SNOWFX_GENERATOR_ANIMATED);
}

TEST(Snowfall, RejectsBadRanges) {
    SnowRun r = small_run(10);
    r.set("scale_min", 0.5);
    r.set("scale_max", 0.3);
    try {
        r.run();
        FAIL() << "scale_min > scale_max accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("scale"), std::string::npos);
    }
}
