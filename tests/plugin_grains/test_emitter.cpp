// The pour source (grains/grain_emitter.h): grains enter at the asked rate,
// inside the disc, never overlapping; a mouth too narrow for the rate makes
// grains late instead; the stream is fixed by the seed.
#include "grains/grain_emitter.h"
#include "snowfx/common/constants.h"

#include "abi/generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.005f;
const double kGrain = 4.0 / 3.0 * snowfx::common::kPi * double(kR) * kR * kR;

EmitterSettings source(double grains_per_s, float radius, const glm::vec3& at) {
    EmitterSettings e;
    e.position = at;
    e.radius = radius;
    e.rate = float(grains_per_s * kGrain);
    e.duration = 0.5f;
    e.grain_radius = kR;
    e.seed = 9;
    return e;
}

// Pours for the source's duration plus 0.2 s (no gravity: the stream only
// leaves at its entry speed) and checks each substep's new grains.
struct Poured {
    size_t emitted = 0, total = 0;
    double worst_overlap = 0, worst_outside = 0;  // fraction of 2 r; metres outside the disc
    GrainSolver solver;
    explicit Poured(const EmitterSettings& e, bool gravity = false)
        : solver([&] {
              SolverSettings s;
              if (!gravity) s.gravity = glm::vec3(0.0f);
              return s;
          }(),
                 nullptr) {
        GrainEmitter pour(e);
        total = pour.total();
        const float dt = 1.0f / 480;
        for (int k = 1; k <= int((e.duration + 0.2f) / dt); ++k) {
            const size_t before = solver.size();
            pour.emit(solver, double(k) * dt);
            const auto& x = solver.positions();
            for (size_t i = before; i < x.size(); ++i) {
                const glm::vec3 d = x[i] - e.position;
                worst_outside = std::max(worst_outside, double(std::hypot(d.x, d.z) - std::max(e.radius, 0.1f * kR)));
                EXPECT_FLOAT_EQ(d.y, 0.0f) << "a grain entered off the disc's plane";
                for (size_t j = 0; j < i; ++j)
                    worst_overlap = std::max(worst_overlap, double(1 - glm::length(x[i] - x[j]) / (2 * kR)));
            }
            solver.substep(dt);
        }
        emitted = pour.emitted();
    }
};

}  // namespace

// Every rate a wide mouth can pass: the count is the rate times the time,
// exactly (floor), whatever the rate; far from the origin too.
TEST(GrainEmitter, PoursTheRateAskedForInsideTheDisc) {
    for (double rate : {40.0, 200.0, 800.0})
        for (glm::vec3 at : {glm::vec3(0, 1, 0), glm::vec3(1e3f, -30, 2e2f)}) {
            Poured p(source(rate, 8 * kR, at));
            // The rate reaches the emitter as a float: its count is that
            // rate's, rate x time exactly (floor).
            const EmitterSettings e = source(rate, 8 * kR, at);
            EXPECT_EQ(p.total, size_t(std::floor(0.5 * double(e.rate) / kGrain + 1e-9))) << rate;
            EXPECT_NEAR(double(p.total), rate * 0.5, 1.0) << rate;
            EXPECT_EQ(p.emitted, p.total) << "rate " << rate << ": late grains from a wide mouth";
            EXPECT_LE(p.worst_outside, 1e-4) << rate;
            EXPECT_LE(p.worst_overlap, 0.0) << "rate " << rate << ": a grain entered overlapping another";
        }
}

// A point source passes one grain per clearance at its entry speed
// (0.5 m/s / 2.2 r = 45 grains/s for 5 mm grains): asked for more, it pours
// what it can, late but never overlapping.
TEST(GrainEmitter, ANarrowMouthPoursLateNotOverlapping) {
    Poured p(source(400, 0, glm::vec3(0, 1, 0)));
    EXPECT_EQ(p.total, 200u);
    EXPECT_LT(p.emitted, p.total);
    EXPECT_GT(p.emitted, 10u);
    EXPECT_LE(p.worst_overlap, 0.0);
    const Poured slow(source(20, 0, glm::vec3(0, 1, 0)));
    EXPECT_EQ(slow.emitted, slow.total) << "a slow stream fits through a point";
}

TEST(GrainEmitter, SameSeedSameStream) {
    Poured a(source(200, 6 * kR, glm::vec3(0, 1, 0)), true), b(source(200, 6 * kR, glm::vec3(0, 1, 0)), true);
    ASSERT_EQ(a.solver.size(), b.solver.size());
    EXPECT_EQ(std::memcmp(a.solver.positions().data(), b.solver.positions().data(),
                          a.solver.size() * sizeof(glm::vec3)),
              0);
    EmitterSettings other = source(200, 6 * kR, glm::vec3(0, 1, 0));
    other.seed = 10;
    Poured c(other, true);
    ASSERT_GT(c.solver.size(), 0u);
    EXPECT_NE(c.solver.positions()[0], a.solver.positions()[0]) << "the seed draws the spots";
}

TEST(GrainEmitter, BadSettingsNameTheParameter) {
    auto message = [](auto edit) {
        EmitterSettings e = source(100, 0.01f, glm::vec3(0, 1, 0));
        edit(e);
        try {
            GrainEmitter g(e);
        } catch (const snowfx::plugin::InvalidArgument& x) {
            return std::string(x.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_NE(message([](EmitterSettings& e) { e.rate = -1; }).find("pour_rate"), std::string::npos);
    EXPECT_NE(message([](EmitterSettings& e) { e.radius = NAN; }).find("pour_radius"), std::string::npos);
    EXPECT_NE(message([](EmitterSettings& e) { e.duration = -2; }).find("pour_time"), std::string::npos);
    EXPECT_NE(message([](EmitterSettings& e) { e.position.y = INFINITY; }).find("pour_position"), std::string::npos);
    EXPECT_NE(message([](EmitterSettings& e) { e.grain_radius = 0; }).find("grain_radius"), std::string::npos);
}
