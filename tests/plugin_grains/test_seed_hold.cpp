// Seeds only where the preset holds them (grains/seed_hold.h): on a face no
// steeper than the angle every seed is kept, on a steeper face none (the
// generator's face angle: atan μk), and in
// a concave corner (a steep wall rising from a floor that holds) only the
// wedge leaning on the floor's snow; with up along each axis, at the origin
// and 1e4 m away; the same on 1 and 2 threads.
#include "corner_host.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/host_collision.h"
#include "grains/repose.h"
#include "grains/seed_hold.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.005f;
const float kAngle = glm::radians(42.0f);  // the granular preset's

using corner_host::Corner;
using corner_host::Frame;
using corner_host::Layer;

// The snow: the layer within 12 r of the host, 20 r to either side of the
// corner along e and w.
constexpr float kLayerDepth = 12 * kR, kLayerHalf = 20 * kR;

struct Case {
    std::vector<glm::vec4> seeds;
    std::vector<SeedColumn> columns;
    SeedHold hold;
};

Case run(const Corner& host, uint64_t seed = 5) {
    const Layer region(host, kLayerDepth, kLayerHalf);
    Case c;
    const glm::vec3 lo = host.f.at - glm::vec3(50 * kR), hi = host.f.at + glm::vec3(50 * kR);
    c.seeds = seed_grains(region, lo, hi, kR, seed);
    c.columns = compact_seeds(region, &host, c.seeds, kStartPacking, host.f.up);
    c.hold = hold_seeds(c.columns, c.seeds, kStartPacking, kAngle, host.f.up);
    return c;
}

std::string where(const Frame& f) {
    return "up (" + std::to_string(f.up.x) + "," + std::to_string(f.up.y) + "," + std::to_string(f.up.z) + ") at (" +
           std::to_string(f.at.x) + "," + std::to_string(f.at.y) + "," + std::to_string(f.at.z) + ")";
}

}  // namespace

// One tilted face: at 30° and 40° (up to the angle) every seed standing on
// it is kept; at 45° and 60° none is (nothing that holds is near).
TEST(SeedHold, AFaceKeepsItsSeedsOnlyUpToTheAngle) {
    for (const Frame& f : corner_host::corner_frames())
        for (float deg : {30.0f, 40.0f, 45.0f, 60.0f}) {
            const Corner host(f, glm::radians(deg), true);
            const Case c = run(host);
            ASSERT_GT(c.seeds.size(), 1000u) << where(f);
            size_t on_face = 0, kept_on_face = 0;
            for (size_t i = 0; i < c.seeds.size(); ++i) {
                const SeedColumn& col = c.columns[i];
                if (!col.closed || col.floor_slope > 0.5f * 3.14159265f) continue;  // the layer's ends
                ++on_face;
                kept_on_face += c.hold.held[i];
                EXPECT_NEAR(col.floor_slope, glm::radians(deg), 1e-3f) << where(f);
            }
            ASSERT_GT(on_face, c.seeds.size() * 8 / 10) << where(f) << ", " << deg << " deg";
            if (deg <= 42) {
                EXPECT_EQ(kept_on_face, on_face) << where(f) << ", " << deg << " deg";
            } else {
                EXPECT_EQ(kept_on_face, 0u) << where(f) << ", " << deg << " deg";
                EXPECT_EQ(c.hold.dropped, c.seeds.size()) << where(f) << ", " << deg << " deg";
            }
            // The dropped volume is the dropped grains'.
            const double v = 4.0 / 3.0 * 3.14159265358979 * kR * kR * kR;
            EXPECT_NEAR(c.hold.dropped_m3, double(c.hold.dropped) * v, 1e-6 * c.hold.dropped_m3 + 1e-15);
        }
}

// The generator's rule with the granular preset's angles: a face keeps its
// seeds up to the kinetic friction angle atan μk (31° for μk 0.6), not up to
// the pile's 42°: at 25° and 30° every seed standing on the face is kept,
// at 33°, 37° and 41° none (a layer there slides: survey_plugin_grains_slope
// thickness=5,10,20,40, docs/grains-speed.md). On main's rule (the pile's
// angle for the face) the seeds at 33-41° are kept and this fails.
TEST(SeedHold, AFaceKeepsItsSeedsOnlyUpToTheKineticFrictionAngle) {
    const ReposePreset& granular = repose_preset("granular");
    const HoldAngles angles = hold_angles(glm::radians(granular.angle_deg), granular.kinetic_friction);
    EXPECT_NEAR(glm::degrees(angles.face), glm::degrees(std::atan(granular.kinetic_friction)), 1e-4);
    ASSERT_EQ(angles.wedge, glm::radians(granular.angle_deg));
    for (const Frame& f : corner_host::corner_frames())
        for (float deg : {25.0f, 30.0f, 33.0f, 37.0f, 41.0f}) {
            const Corner host(f, glm::radians(deg), true);
            const Layer region(host, kLayerDepth, kLayerHalf);
            const glm::vec3 lo = host.f.at - glm::vec3(50 * kR), hi = host.f.at + glm::vec3(50 * kR);
            std::vector<glm::vec4> seeds = seed_grains(region, lo, hi, kR, 5);
            const std::vector<SeedColumn> columns = compact_seeds(region, &host, seeds, kStartPacking, f.up);
            const SeedHold hold = hold_seeds(columns, seeds, kStartPacking, angles, f.up);
            size_t on_face = 0, kept = 0;
            for (size_t i = 0; i < seeds.size(); ++i) {
                if (!columns[i].closed || columns[i].floor_slope > 0.5f * 3.14159265f) continue;  // the ends
                ++on_face;
                kept += hold.held[i];
            }
            ASSERT_GT(on_face, seeds.size() * 8 / 10) << where(f) << ", " << deg << " deg";
            if (glm::radians(deg) <= std::atan(granular.kinetic_friction))
                EXPECT_EQ(kept, on_face) << where(f) << ", " << deg << " deg";
            else
                EXPECT_EQ(kept, 0u) << where(f) << ", " << deg << " deg";
        }
    // Never steeper than the pile: a preset whose atan μk exceeds its angle.
    EXPECT_EQ(hold_angles(glm::radians(30.0f), 1.0f).face, glm::radians(30.0f));
}

// A 60° wall rising from a flat floor: every seed over the floor is kept;
// over the wall only a wedge next to the corner, within the reach across
// and under the floor's snow raised by the angle; every seed farther up the
// wall is dropped. On main's code (no rule) every seed is kept and the
// last expectations fail.
TEST(SeedHold, ACornerKeepsTheWedgeLeaningOnTheFloorsSnow) {
    for (const Frame& f : corner_host::corner_frames()) {
        const Corner host(f, glm::radians(60.0f), false);
        const Case c = run(host);
        ASSERT_GT(c.seeds.size(), 1000u) << where(f);
        const float ulp = std::max(1e-6f, 4e-7f * glm::length(f.at));
        size_t wedge = 0, far_up = 0, floor_seeds = 0;
        for (size_t i = 0; i < c.seeds.size(); ++i) {
            const glm::vec3 q = glm::vec3(c.seeds[i]) - f.at;
            const float s = glm::dot(f.e, q);
            const SeedColumn& col = c.columns[i];
            if (!col.closed) continue;
            if (col.floor_slope <= kAngle) {  // over the floor
                ++floor_seeds;
                EXPECT_TRUE(c.hold.held[i]) << where(f) << ", seed " << i;
                continue;
            }
            if (col.floor_slope > 0.5f * 3.14159265f) continue;  // the layer's ends
            // Over the wall: leaning on floor columns (s <= ~0) within the reach.
            if (c.hold.held[i]) {
                ++wedge;
                EXPECT_LE(s, kHoldReach * kR + 2 * ulp) << where(f) << ", seed " << i;
            }
            if (s > (kHoldReach + 1) * kR) {
                ++far_up;
                EXPECT_FALSE(c.hold.held[i]) << where(f) << ", seed " << i << " at s = " << s / kR << " r";
            }
        }
        EXPECT_GT(floor_seeds, 300u) << where(f);
        EXPECT_GT(wedge, 10u) << where(f);
        EXPECT_GT(far_up, 300u) << where(f);
        EXPECT_GE(c.hold.dropped, far_up) << where(f);
    }
}

// The rule's result does not depend on the thread count.
TEST(SeedHold, TheSameOnAnyThreadCount) {
    const Corner host(corner_host::corner_frames()[4], glm::radians(60.0f), false);
    Case one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = run(host);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = run(host);
    }
    EXPECT_EQ(one.hold.held, two.hold.held);
    EXPECT_EQ(one.hold.dropped, two.hold.dropped);
}
