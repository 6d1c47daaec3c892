#include "host/turntable.h"

#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

using namespace snowfx;
using namespace snowfx::host;

namespace {
Scene orbit_scene(double degrees, int frames) {
    Scene s;
    s.render.frame_start = 1;
    s.render.frame_end = frames;
    s.camera.position = {0, 1, 5};
    s.camera.look_at = {0, 1, 0};
    s.turntable.enabled = true;
    s.turntable.frames = frames;
    s.turntable.degrees_per_cycle = glm::radians(degrees);
    s.turntable.target = "camera";
    return s;
}
}  // namespace

TEST(Turntable, LoopsSeamlesslyBitForBit) {
    for (double degrees : {360.0, 720.0, 30.0, -90.0}) {
        Scene s = orbit_scene(degrees, 24);
        for (int f : {1, 5, 17, 24}) {
            CameraDesc a = turntable_camera(s, f), b = turntable_camera(s, f + 24), c = turntable_camera(s, f - 48);
            EXPECT_EQ(a.position, b.position) << degrees << " frame " << f;
            EXPECT_EQ(a.position, c.position) << degrees << " frame " << f;
            EXPECT_EQ(a.up, b.up);
        }
        // The first frame after a cycle continues smoothly: the step from the
        // last frame to the next cycle's first equals an ordinary step.
        double last = turntable_angle(s.turntable, 1, 24), next = turntable_angle(s.turntable, 1, 25);
        double prev = turntable_angle(s.turntable, 1, 23);
        if (degrees == 360.0) {
            EXPECT_NEAR(std::remainder(next - last, 2 * glm::pi<double>()), last - prev, 1e-12);
        }
    }
}

TEST(Turntable, QuarterCycleIsAQuarterTurn) {
    Scene s = orbit_scene(360, 8);
    CameraDesc c = turntable_camera(s, 3);  // 2 of 8 frames: 90 degrees about +Y
    EXPECT_NEAR(c.position.x, 5, 1e-12);
    EXPECT_NEAR(c.position.y, 1, 1e-12);
    EXPECT_NEAR(c.position.z, 0, 1e-12);
    EXPECT_NEAR(glm::length(c.position - c.look_at), 5, 1e-12);  // distance to the target kept
}

TEST(Turntable, SwingStaysWithinHalfTheDegrees) {
    Scene s = orbit_scene(40, 30);
    double hi = 0;
    for (int f = 1; f <= 30; ++f) {
        double a = turntable_angle(s.turntable, 1, f);
        EXPECT_LE(std::fabs(a), glm::radians(20.0) + 1e-12);
        hi = std::max(hi, std::fabs(a));
    }
    EXPECT_GT(hi, glm::radians(19.0));
}

TEST(Turntable, PivotIsFixed) {
    TurntableDesc t;
    t.enabled = true;
    t.pivot = {1, 0, 2};
    glm::dmat4 r = turntable_rotation(t, 1.234);
    glm::dvec4 p = r * glm::dvec4(t.pivot, 1);
    EXPECT_NEAR(p.x, 1, 1e-12);
    EXPECT_NEAR(p.z, 2, 1e-12);
}
