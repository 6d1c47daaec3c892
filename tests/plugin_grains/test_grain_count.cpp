// The radius for a grain count (grains/grain_count.h): on a host with a flat
// floor and a face steeper than the face angle (atan μk, 31° for the
// granular preset), the grains made, the seeds the hold rule keeps, number
// the target within the 2 % asked; with up along each axis, at the origin
// and 1e4 m away, for two targets. The volume's radius (main's: the mold's
// volume holds the target's seeds) makes far fewer, since the steep face's
// seeds are dropped: the test checks that too, so the host does tell them
// apart: main's choice, the volume's radius, makes < 80 % of the target and
// fails the 2 % asked.
#include "corner_host.h"
#include "grains/grain_count.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/repose.h"
#include "grains/seed_hold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kDepth = 0.06f, kHalf = 0.2f;  // m: the snow's depth, and half its extent along e and w

using corner_host::Corner;
using corner_host::Frame;
using corner_host::Layer;

std::string where(const Frame& f, double target) {
    return "up (" + std::to_string(f.up.x) + "," + std::to_string(f.up.y) + "," + std::to_string(f.up.z) + ") at (" +
           std::to_string(f.at.x) + "," + std::to_string(f.at.y) + "," + std::to_string(f.at.z) + "), target " +
           std::to_string(target);
}

// Seeds at `radius`, compacted and held as the generator does: the count made.
size_t made_at(const Layer& region, const Corner& host, float radius, const HoldAngles& angles) {
    const glm::vec3 lo = host.f.at - glm::vec3(2 * kHalf), hi = host.f.at + glm::vec3(2 * kHalf);
    std::vector<glm::vec4> seeds = seed_grains(region, lo, hi, radius, 1);
    const std::vector<SeedColumn> columns = compact_seeds(region, &host, seeds, kStartPacking, host.f.up);
    return seeds.size() - hold_seeds(columns, seeds, kStartPacking, angles, host.f.up).dropped;
}

}  // namespace

// A floor and a 45° face: the radius found makes the target's grains within
// 2 %; the volume's radius (every seed counted) makes < 80 % of them.
TEST(GrainCount, TheGrainsMadeNumberTheTargetOnAHostWithSteepFaces) {
    const ReposePreset& granular = repose_preset("granular");
    const HoldAngles angles = hold_angles(glm::radians(granular.angle_deg), granular.kinetic_friction);
    const float wall = glm::radians(45.0f);
    // The layer's volume: kDepth over the floor's half and (measured along
    // up) kDepth / cos(wall) over the face's, 2 kHalf wide (the corner's
    // sliver aside): the first guess only.
    const double volume = 2.0 * kHalf * kHalf * kDepth * (1 + 1 / std::cos(double(wall)));
    for (const Frame& f : corner_host::corner_frames())
        for (double target : {8000.0, 20000.0}) {
            const Corner host(f, wall);
            const Layer region(host, kDepth, kHalf);
            const glm::vec3 lo = f.at - glm::vec3(2 * kHalf), hi = f.at + glm::vec3(2 * kHalf);
            const GrainCount n =
                radius_for_grains(region, &host, lo, hi, volume, target, 1, &angles, kStartPacking, f.up, 0.02, 4);
            ASSERT_GT(n.radius, 0.0f) << where(f, target);
            // What it reports is what seeding at that radius makes.
            const size_t made = made_at(region, host, n.radius, angles);
            EXPECT_EQ(made, n.made) << where(f, target);
            EXPECT_NEAR(double(made) / target, 1.0, 0.02) << where(f, target) << ", " << n.passes << " passes";
            EXPECT_LT(n.made, n.seeded) << where(f, target);  // the face's seeds were dropped
            // The volume's radius, main's choice: far short of the target.
            const size_t main_made = made_at(region, host, radius_for_seeds(volume, target), angles);
            EXPECT_LT(double(main_made), 0.8 * target) << where(f, target);
        }
}

// With no rule (no angles) the seeds are the grains made: the count is the
// target's on a flat floor too, and the radius the same however far away.
TEST(GrainCount, WithoutTheRuleTheSeedsNumberTheTarget) {
    for (const Frame& f : corner_host::corner_frames()) {
        const Corner host(f, 0.0f);  // both halves flat
        const Layer region(host, kDepth, kHalf);
        const glm::vec3 lo = f.at - glm::vec3(2 * kHalf), hi = f.at + glm::vec3(2 * kHalf);
        const double volume = 4.0 * kHalf * kHalf * kDepth;
        const GrainCount n = radius_for_grains(region, &host, lo, hi, volume, 10000, 1, nullptr, kStartPacking, f.up);
        EXPECT_EQ(n.made, n.seeded) << where(f, 10000);
        EXPECT_NEAR(double(n.made) / 10000, 1.0, 0.02) << where(f, 10000);
    }
}
