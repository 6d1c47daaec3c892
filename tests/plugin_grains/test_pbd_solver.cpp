// The PBD grain solver against analytic results: free fall, Coulomb sliding
// on slopes, host contact, overlap, cohesion, determinism, bad settings.
#include "grain_scenes.h"
#include "splat_png.h"

#include "abi/generator.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <cstring>
#include <functional>
#include <memory>

using namespace snowfx::plugin::grains;
using snowfx::plugin::InvalidArgument;

namespace {

constexpr float kG = 9.81f;

std::shared_ptr<PlaneSdf> ground() { return std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f); }

// Plane through the origin tilted by `deg` about z (downhill is +x).
std::shared_ptr<PlaneSdf> slope(float deg) {
    float a = glm::radians(deg);
    return std::make_shared<PlaneSdf>(glm::vec3(std::sin(a), std::cos(a), 0), 0.0f);
}

}  // namespace

// Symplectic Euler from rest: y_n = y_0 - g dt² n(n+1)/2, i.e. ½gt² plus the
// method's known first-order error ½ g t dt.
TEST(GrainSolver, FreeFallMatchesHalfGTSquared) {
    SolverSettings s;
    s.damping = 0;
    GrainSolver solver(s, nullptr);
    const float y0 = 10.0f, r = 0.05f, dt = 1.0f / 1000;
    solver.add_grain({0, y0, 0}, r);
    const int n = 500;
    for (int k = 0; k < n; ++k) solver.substep(dt);
    const double t = n * dt, fall = y0 - solver.positions()[0].y;
    const double discrete = 0.5 * kG * dt * dt * n * (n + 1.0);
    // Rounding of the float position: at most half an ulp of y0 per step.
    const double rounding = n * 0.5 * double(std::nextafter(y0, 2 * y0) - y0);
    EXPECT_NEAR(fall, discrete, rounding);
    EXPECT_NEAR(fall, 0.5 * kG * t * t, 0.5 * kG * t * dt * 1.001 + rounding);
    EXPECT_NEAR(solver.velocities()[0].y, -kG * t, 1e-3 * kG * t);
}

// Coulomb: a grain on a slope stays when tan θ < μs and otherwise slides with
// a = g (sin θ − μk cos θ); the position-based friction reproduces this
// exactly per substep, so the slide distance is a dt² n(n+1)/2.
TEST(GrainSolver, GrainsStayOnTenDegreeSlope) {
    SolverSettings s;
    s.static_friction = 0.5f, s.kinetic_friction = 0.4f, s.damping = 0;
    GrainSolver solver(s, slope(10));
    const float r = 0.01f, a = glm::radians(10.0f);
    const glm::vec3 n(std::sin(a), std::cos(a), 0), down(std::cos(a), -std::sin(a), 0);
    std::vector<glm::vec3> start;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            glm::vec3 p = n * r + down * (2.0f * r * float(i)) + glm::vec3(0, 0, 2.0f * r * float(k));
            solver.add_grain(p, r);
            start.push_back(p);
        }
    for (int k = 0; k < 400; ++k) solver.substep(1.0f / 400);
    for (size_t i = 0; i < start.size(); ++i)
        EXPECT_LT(glm::length(solver.positions()[i] - start[i]), 0.01f * r) << "grain " << i;
}

TEST(GrainSolver, GrainSlidesOffSeventyDegreeSlopeAtKineticRate) {
    SolverSettings s;
    s.static_friction = 0.5f, s.kinetic_friction = 0.4f, s.damping = 0;
    GrainSolver solver(s, slope(70));
    const float r = 0.01f, a = glm::radians(70.0f), dt = 1.0f / 400;
    const glm::vec3 n(std::sin(a), std::cos(a), 0), down(std::cos(a), -std::sin(a), 0);
    solver.add_grain(n * r, r);
    const int steps = 200;
    for (int k = 0; k < steps; ++k) solver.substep(dt);
    const double acc = kG * (std::sin(a) - s.kinetic_friction * std::cos(a));
    const double expected = acc * dt * dt * steps * (steps + 1.0) / 2;
    const glm::vec3 p = solver.positions()[0];
    EXPECT_NEAR(glm::dot(p, down), expected, 1e-3 * expected);
    EXPECT_NEAR(glm::dot(p, n), r, 1e-3 * r);  // stays on the surface
}

// Calibration of the Coulomb part of the friction model: for several μ a
// grain rests on a slope 2° shallower than atan(μs) and slides on one 2°
// steeper (the position-based static cone |Δx_t| < μs d is exactly Coulomb's
// tan θ < μs for one contact). This is the "friction-implied" angle of a
// single contact; a pile's angle is a different, collective property (see
// test_pile.cpp).
TEST(GrainSolver, SlidingStartsAtTheCoulombAngle) {
    const float r = 0.01f, dt = 1.0f / 400;
    for (float mu : {0.3f, 0.6f, 1.0f}) {
        const float onset = glm::degrees(std::atan(mu));
        for (float off : {-2.0f, 2.0f}) {
            SolverSettings s;
            s.static_friction = s.kinetic_friction = mu, s.damping = 0;
            const float deg = onset + off, a = glm::radians(deg);
            GrainSolver solver(s, slope(deg));
            const glm::vec3 n(std::sin(a), std::cos(a), 0), down(std::cos(a), -std::sin(a), 0);
            solver.add_grain(n * r, r);
            for (int k = 0; k < 200; ++k) solver.substep(dt);
            const double slid = glm::dot(solver.positions()[0], down);
            if (off < 0) {
                EXPECT_LT(std::abs(slid), 1e-3 * r) << "mu " << mu << " at " << deg << " deg";
            } else {
                // a = g (sin θ - μ cos θ), symplectic Euler: a dt² n(n+1)/2.
                const double acc = kG * (std::sin(a) - mu * std::cos(a));
                const double expected = acc * dt * dt * 200 * 201 / 2;
                EXPECT_NEAR(slid, expected, 1e-2 * expected)
                    << "mu " << mu << " at " << deg << " deg";
            }
        }
    }
}

// A layer of grains touching each other on a host slope obeys Coulomb like
// a single grain: it stays where tan θ < μk < μs (30°, μs 0.7, μk 0.6) and
// slides at the kinetic rate where tan θ > μs (60°; within 10 %: measured
// 4-6 % slower than one grain). With μk < tan θ < μs a layer at rest stays,
// but any grain kicked faster than (μs cos θ - sin θ) g dt (2 mm/s here) by
// its neighbours slides on and accelerates, as Coulomb's law says. The grains' contacts with each other
// resist nothing while they move together; before the host's friction was
// combined with them by size (pbd_solver.cpp solve_friction) it was divided
// by their count and the 30° layer slid about 15 radii in a second.
namespace {

struct LayerRun {
    double mean_downhill = 0;  // m
    size_t grains = 0, asleep = 0;
};

LayerRun layer_on_slope(float deg, float seconds) {
    SolverSettings s;
    s.static_friction = 0.7f, s.kinetic_friction = 0.6f, s.rolling_resistance = 0.1f, s.cohesion = 0;
    s.damping = 0, s.sleep_velocity = 0.005f;
    const float r = 0.005f, a = glm::radians(deg), dt = 1.0f / 480;
    const glm::vec3 n(std::sin(a), std::cos(a), 0), down(std::cos(a), -std::sin(a), 0), across(0, 0, 1);
    GrainSolver solver(s, slope(deg));
    // A hexagonal layer of touching grains (spacing 1.98 r: slightly pressed,
    // so the relaxation leaves them in contact), 12 x 12.
    for (int i = 0; i < 12; ++i)
        for (int k = 0; k < 12; ++k) {
            const float u = 1.98f * r * (float(i) + 0.5f * float(k % 2)), w = 1.98f * r * 0.866f * float(k);
            solver.add_grain(n * r + down * u + across * w, r);
        }
    solver.relax_overlaps(4, 8);
    const std::vector<glm::vec3> start = solver.positions();
    for (int k = 0; k < int(seconds / dt); ++k) solver.substep(dt);
    LayerRun out;
    out.grains = solver.size();
    for (size_t i = 0; i < solver.size(); ++i) {
        out.mean_downhill += glm::dot(solver.positions()[i] - start[i], down) / double(solver.size());
        out.asleep += solver.asleep()[i];
    }
    return out;
}

}  // namespace

TEST(GrainSolver, LayerOfGrainsStaysOnThirtyDegreeHostSlope) {
    const LayerRun run = layer_on_slope(30, 0.5f);
    std::printf("30 deg layer: mean downhill %.3f r, %zu of %zu asleep\n", run.mean_downhill / 0.005, run.asleep,
                run.grains);
    // The first substeps settle the relaxed layer by a fraction of a radius;
    // the bug's slide went on for 15 r in a second.
    EXPECT_LT(std::abs(run.mean_downhill), 0.005) << "tan 30 < mu_s 0.7: the layer must hold";
    EXPECT_EQ(run.asleep, run.grains);
}

TEST(GrainSolver, LayerOfGrainsSlidesOffSixtyDegreeHostSlopeAtKineticRate) {
    const float t = 0.5f, dt = 1.0f / 480, a = glm::radians(60.0f);
    const LayerRun run = layer_on_slope(60, t);
    const int steps = int(t / dt);
    // a = g (sin θ - μk cos θ), symplectic Euler: a dt² n(n+1)/2.
    const double expected = kG * (std::sin(a) - 0.6 * std::cos(a)) * dt * dt * steps * (steps + 1.0) / 2;
    std::printf("60 deg layer: mean downhill %.4f m, Coulomb kinetic %.4f m\n", run.mean_downhill, expected);
    EXPECT_NEAR(run.mean_downhill, expected, 0.1 * expected);
}

// Sleeping grains are skipped, not ignored: a settled layer, all asleep,
// costs no active grains; a grain dropped on it wakes the sleepers it comes
// near, lands on them (does not fall through to the ground) and the layer
// goes back to sleep.
TEST(GrainSolver, SleepersAreSkippedUntilAnAwakeGrainComesNear) {
    SolverSettings s;
    s.damping = 1.0f, s.sleep_velocity = 0.005f;
    const float r = 0.005f, dt = 1.0f / 480;
    GrainSolver solver(s, ground());
    for (int i = 0; i < 10; ++i)
        for (int k = 0; k < 10; ++k) solver.add_grain({2.02f * r * float(i), r, 2.02f * r * float(k)}, r);
    SubstepStats st;
    for (int k = 0; k < 20; ++k) st = solver.substep(dt);
    ASSERT_EQ(st.sleeping, solver.size()) << "a layer resting on the ground falls asleep";
    st = solver.substep(dt);
    EXPECT_EQ(st.active, 0u) << "an all-asleep substep works on no grain";
    const glm::vec3 drop(2.02f * r * 4.5f, 6 * r, 2.02f * r * 4.5f);  // above a pocket between four grains
    solver.add_grain(drop, r);
    size_t woken = 0;
    for (int k = 0; k < 240; ++k) woken += solver.substep(dt).woken;
    EXPECT_GT(woken, 0u);
    const glm::vec3 landed = solver.positions().back();
    // Resting in the pocket of four touching grains of the layer: centre
    // sqrt(2) r above theirs (not on the ground, y = r).
    EXPECT_NEAR(landed.y, r + std::sqrt(2.0f) * r, 0.1f * r);
    for (size_t i = 0; i + 1 < solver.size(); ++i)
        EXPECT_GT(glm::length(solver.positions()[i] - landed), 1.95f * r) << "no overlap with grain " << i;
    EXPECT_EQ(solver.substep(dt).sleeping, solver.size()) << "and everything is asleep again";
}

// Grains poured on a box host (an OpenVDB level set of its mesh) standing
// on the ground: none ends inside the box (true distance >= r minus a
// tolerance of the level set's resolution) nor deeply overlaps another.
TEST(GrainSolver, NoGrainInsideLevelSetHostOrOverlapping) {
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    const glm::vec3 c(0, 0.05f, 0), h(0.06f, 0.05f, 0.06f);
    grains_test::box_mesh(c, h, pos, idx);
    const float r = 0.01f, voxel = 0.004f;
    auto box = std::make_shared<LevelSetSdf>(pos, idx, voxel, 6.0f);
    auto host = std::make_shared<UnionSdf>(std::vector<std::shared_ptr<const HostSdf>>{box, ground()});
    SolverSettings s;
    s.static_friction = s.kinetic_friction = 0.4f;
    s.damping = 1.0f;
    GrainSolver solver(s, host);
    for (int y = 0; y < 6; ++y)  // a block of grains above the box
        for (int z = 0; z < 5; ++z)
            for (int x = 0; x < 5; ++x)
                solver.add_grain(glm::vec3(-0.045f + 0.0225f * x + 0.001f * (y % 2), 0.13f + 0.0225f * y,
                                           -0.045f + 0.0225f * z + 0.001f * (x % 2)),
                                 r);
    for (int k = 0; k < 600; ++k) solver.substep(1.0f / 400);
    BoxSdf exact(c, h);
    float worst_exact = std::numeric_limits<float>::max(), worst_ls = worst_exact;
    for (size_t i = 0; i < solver.size(); ++i) {
        worst_exact = std::min(worst_exact, exact.distance(solver.positions()[i]) - r);
        worst_ls = std::min(worst_ls, host->distance(solver.positions()[i]) - r);
        EXPECT_GE(solver.positions()[i].y, r * 0.98f) << "grain " << i << " below the ground";
    }
    EXPECT_GE(worst_ls, -0.02f * r);          // the solver's own view of the host
    EXPECT_GE(worst_exact, -0.5f * voxel);    // the level set is exact to within half a voxel
    EXPECT_LT(grains_test::worst_overlap_fraction(solver.positions(), solver.radii()), 0.05);
    grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/box_host.png", solver.positions(), solver.radii(), 2);
}

// A wall 3 grains thick, 12 rows high and 6 long, stacked like bricks
// (rows alternate by one radius across the wall, so every row has a grain
// overhanging each face, resting on a single grain below it with its
// contact normal 30° off vertical). With μ = 0.1 < tan 30° such a grain
// slides off and the wall crumbles; cohesion ties it to its row and the
// wall stands.
static float wall_height_after(float cohesion) {
    SolverSettings s;
    s.static_friction = s.kinetic_friction = 0.1f;
    s.cohesion = cohesion;
    s.damping = 1.0f;
    GrainSolver solver(s, ground());
    const float r = 0.01f;
    for (int y = 0; y < 12; ++y)
        for (int z = 0; z < 6; ++z)
            for (int x = 0; x < 3; ++x)
                solver.add_grain(glm::vec3((2 * x + (y % 2)) * r, r + y * std::sqrt(3.0f) * r, 2 * z * r), r);
    for (int k = 0; k < 800; ++k) solver.substep(1.0f / 400);
    float top = 0;
    for (auto& p : solver.positions()) top = std::max(top, p.y + r);
    grains_test::splat_grains(std::string(SNOWFX_TEST_TMP) + "/wall_cohesion" + std::to_string(int(cohesion * 10)) +
                                  ".png",
                              solver.positions(), solver.radii(), 2);
    return top;
}

TEST(GrainSolver, CohesionLetsAWallStand) {
    const float initial = 11 * std::sqrt(3.0f) * 0.01f + 2 * 0.01f;
    float dry = wall_height_after(0.0f), wet = wall_height_after(0.5f);
    EXPECT_LT(dry, 0.6f * initial) << "a dry wall should fall";
    EXPECT_GT(wet, 0.9f * initial) << "a cohesive wall should stand";
}

// Same inputs, different thread counts: bit-identical positions.
TEST(GrainSolver, DeterministicAcrossThreadCounts) {
    auto run = [](int threads, bool rotation) {
        tbb::task_arena arena(threads);
        std::vector<glm::vec3> out;
        arena.execute([&] {
            SolverSettings s;
            s.rotation = rotation;
            s.cohesion = 0.2f;
            s.damping = 0.5f;
            s.sleep_velocity = 0.002f;
            GrainSolver solver(s, ground());
            BoxSdf block({0, 0.1f, 0}, {0.06f, 0.05f, 0.06f});
            for (auto& g : seed_grains(block, {-0.06f, 0.05f, -0.06f}, {0.06f, 0.15f, 0.06f}, 0.005f, 11))
                solver.add_grain(glm::vec3(g), g.w);
            solver.relax_overlaps(2, 4);
            for (int k = 0; k < 100; ++k) solver.substep(1.0f / 400);
            out = solver.positions();
            // Rotating grains: their angular velocities too.
            if (rotation) out.insert(out.end(), solver.angular_velocities().begin(), solver.angular_velocities().end());
        });
        return out;
    };
    for (bool rotation : {false, true}) {
        auto one = run(1, rotation), two = run(2, rotation), four = run(4, rotation);
        ASSERT_EQ(one.size(), two.size());
        EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(glm::vec3))) << "rotation " << rotation;
        EXPECT_EQ(0, std::memcmp(one.data(), four.data(), one.size() * sizeof(glm::vec3))) << "rotation " << rotation;
    }
}

static std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "(no InvalidArgument thrown)";
}

TEST(GrainSolver, BadSettingsAreRejectedNamingTheParameter) {
    auto with = [](auto edit) {
        SolverSettings s;
        edit(s);
        return message_of([&] { validate(s); });
    };
    EXPECT_NE(with([](SolverSettings& s) { s.static_friction = -0.1f; }).find("static_friction"), std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.kinetic_friction = std::nanf(""); }).find("kinetic_friction"),
              std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.kinetic_friction = 2 * s.static_friction + 1; }).find("kinetic_friction"),
              std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.iterations = 0; }).find("iterations"), std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.cohesion = 1.5f; }).find("cohesion"), std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.rolling_resistance = -0.1f; }).find("rolling_resistance"),
              std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.damping = -1; }).find("damping"), std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.sleep_velocity = std::nanf(""); }).find("sleep_threshold"),
              std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.slide_depth = -1; }).find("slide_depth"), std::string::npos);
    EXPECT_NE(with([](SolverSettings& s) { s.slide_depth = 9; }).find("slide_depth"), std::string::npos);
    GrainSolver solver(SolverSettings{}, nullptr);
    EXPECT_NE(message_of([&] { solver.add_grain({0, 0, 0}, 0.0f); }).find("radius"), std::string::npos);
    EXPECT_NE(message_of([&] { solver.add_grain({0, 0, 0}, -1.0f); }).find("radius"), std::string::npos);
    EXPECT_NE(message_of([&] { solver.add_grain({0, 0, 0}, std::nanf("")); }).find("radius"), std::string::npos);
    EXPECT_NE(message_of([&] { solver.substep(0.0f); }).find("dt"), std::string::npos);
}
