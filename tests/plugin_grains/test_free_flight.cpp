// Free flight (pbd_solver.h): a grain with nothing it could touch along its
// substep's sweep takes its full step, so small grains fall at g t (the
// tunnelling guard capped every grain at r / dt: 0.48 m/s for r = 1 mm at
// the generator's dt = 1/480 s). Grains that could touch something keep the
// guard: a fast grain still lands on a thin host and on another grain
// instead of passing through them.
#include "grain_scenes.h"
#include "snowfx/common/constants.h"

#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kG = 9.81f;
// The generator's default substep: 20 substeps of a 24 fps frame.
constexpr float kDt = 1.0f / 480;

// Symplectic Euler from rest after n substeps: g dt² n(n+1)/2 (½gt² plus the
// method's first-order error ½ g t dt), as in FreeFallMatchesHalfGTSquared.
double discrete_fall(int n) { return 0.5 * kG * double(kDt) * kDt * n * (n + 1.0); }

// Drops one grain of radius r from y0 for n substeps; checks the fall and the
// speed against symplectic Euler with the tolerances of the r = 5 cm test.
void expect_free_fall(GrainSolver& solver, float y0, int n) {
    for (int k = 0; k < n; ++k) solver.substep(kDt);
    const double t = n * double(kDt), fall = y0 - solver.positions()[0].y;
    // Rounding of the float position: at most half an ulp of y0 per step.
    const double rounding = n * 0.5 * double(std::nextafter(y0, 2 * y0) - y0);
    EXPECT_NEAR(fall, discrete_fall(n), rounding);
    EXPECT_NEAR(fall, 0.5 * kG * t * t, 0.5 * kG * t * kDt * 1.001 + rounding);
    EXPECT_NEAR(solver.velocities()[0].y, -kG * t, 1e-3 * kG * t);
}

}  // namespace

// r = 1 mm for 0.5 s: the fall reaches 4.9 m/s, ten times the old cap r/dt.
TEST(FreeFlight, SmallGrainMatchesHalfGTSquared) {
    SolverSettings s;
    s.damping = 0;
    GrainSolver solver(s, nullptr);
    const float y0 = 10.0f;
    solver.add_grain({0, y0, 0}, 0.001f);
    expect_free_fall(solver, y0, 240);
}

// The same with a host: a plane 1 m below where the fall ends, so no contact
// is possible (the host path of the free-flight test is exercised).
TEST(FreeFlight, SmallGrainAboveAFarHostMatchesHalfGTSquared) {
    SolverSettings s;
    s.damping = 0;
    const float y0 = 10.0f;
    const int n = 240;
    const float floor_y = y0 - float(discrete_fall(n)) - 1.0f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), floor_y));
    solver.add_grain({0, y0, 0}, 0.001f);
    expect_free_fall(solver, y0, n);
}

// A level-set host as the generator builds it (voxel r/2, a band of 6
// voxels = 3 r: beyond it the field reads the band's width, not the
// distance): the grain still falls freely above it (its free-flight test
// marches the field along the sweep), then lands on the 1 mm plate at
// 3 m/s (steps of 6 r) instead of passing through it.
TEST(FreeFlight, FastGrainLandsOnAThinLevelSetPlate) {
    SolverSettings s;
    s.damping = 0;
    const float r = 0.001f, top = 0.0f, half_thick = 0.5f * r;
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    grains_test::box_mesh({0, top - half_thick, 0}, {0.02f, half_thick, 0.02f}, pos, idx);
    auto plate = std::make_shared<LevelSetSdf>(pos, idx, 0.5f * r, 6.0f);
    ASSERT_LT(plate->band_width(), 4 * r);  // the narrow band this test is about
    GrainSolver solver(s, plate);
    const float y0 = top + 0.45f;
    solver.add_grain({0, y0, 0}, r);
    // In free flight for 0.2 s (0.2 m, still 0.25 m above the plate).
    expect_free_fall(solver, y0, 96);
    float fastest = 0;
    for (int k = 0; k < 240; ++k) fastest = std::max(fastest, solver.substep(kDt).max_speed);
    EXPECT_GT(fastest, 2.5f);  // m/s: it hit the plate at nearly full speed
    const glm::vec3 p = solver.positions()[0];
    EXPECT_GT(p.y, top + 0.9f * r) << "the grain passed into or through the plate";
    EXPECT_LT(p.y, top + 1.1f * r) << "the grain did not come to rest on the plate";
}

// A fast grain dropped onto a sleeping grain lands on it. The sleeper is
// one of nine (so the solver picks the sleepers near the awake grain, and
// must pick those along the free flyer's whole sweep).
TEST(FreeFlight, FastGrainLandsOnASleepingGrain) {
    SolverSettings s;
    s.damping = 0;
    s.sleep_velocity = 0.01f;
    const float r = 0.001f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    solver.add_grain({0, r, 0}, r);
    for (int k = 0; k < 8; ++k) {
        const float a = float(k) * float(snowfx::common::kPi) / 4;
        solver.add_grain({0.05f * std::cos(a), r, 0.05f * std::sin(a)}, r);
    }
    solver.substep(kDt);
    for (size_t i = 0; i < solver.size(); ++i) ASSERT_TRUE(solver.asleep()[i]) << "grain " << i;
    const glm::vec3 rest = solver.positions()[0];
    solver.add_grain({0, 0.3f, 0}, r);
    const size_t a = solver.size() - 1;
    float fastest = 0;
    for (int k = 0; k < 240; ++k) {
        solver.substep(kDt);
        fastest = std::max(fastest, glm::length(solver.velocities()[a]));
        ASSERT_GT(solver.positions()[a].y, solver.positions()[0].y + r) << "passed through at substep " << k;
    }
    EXPECT_GT(fastest, 2.0f);  // m/s: free flight until near (2.4 m/s at impact)
    const glm::vec3 pa = solver.positions()[a], pb = solver.positions()[0];
    EXPECT_NEAR(glm::length(pa - pb), 2 * r, 0.05f * r) << "not resting on the sleeper";
    EXPECT_LT(glm::length(pb - rest), 0.05f * r) << "the sleeper was pushed away";
}

// Rain of isolated grains onto a settled block: flyers take full steps, the
// ones near the block or each other the capped step. Bit-identical whatever
// the thread count, and nothing ends inside the ground or another grain.
TEST(FreeFlight, RainOnABlockIsDeterministicAndDoesNotTunnel) {
    const float r = 0.001f;
    auto run = [&](int threads) {
        tbb::task_arena arena(threads);
        std::vector<glm::vec3> out;
        arena.execute([&] {
            SolverSettings s;
            s.damping = 0;
            s.sleep_velocity = 0.01f;
            GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
            BoxSdf block({0, 0.005f, 0}, {0.01f, 0.005f, 0.01f});
            for (auto& g : seed_grains(block, {-0.01f, 0, -0.01f}, {0.01f, 0.01f, 0.01f}, r, 3))
                solver.add_grain(glm::vec3(g), g.w);
            solver.relax_overlaps(4, 4);
            for (int k = 0; k < 48; ++k) solver.substep(kDt);
            // 150 drops 8-30 cm up over the block, at least 4 r apart.
            std::vector<glm::vec3> drops;
            for (uint64_t k = 0; drops.size() < 150; ++k) {
                glm::vec3 p(0.024f * (grains_test::unit(3 * k) - 0.5f), 0.08f + 0.22f * grains_test::unit(3 * k + 1),
                            0.024f * (grains_test::unit(3 * k + 2) - 0.5f));
                bool apart = true;
                for (auto& q : drops) apart = apart && glm::length(p - q) > 4 * r;
                if (apart) drops.push_back(p);
            }
            for (auto& p : drops) solver.add_grain(p, r);
            float fastest = 0;
            for (int k = 0; k < 240; ++k) fastest = std::max(fastest, solver.substep(kDt).max_speed);
            EXPECT_GT(fastest, 4 * r / kDt) << "no grain flew free (the guard caps speed at r / dt)";
            out = solver.positions();
            for (size_t i = 0; i < solver.size(); ++i)
                EXPECT_GT(out[i].y, 0.9f * solver.radii()[i]) << "grain " << i << " in the ground";
            EXPECT_LT(solver.worst_overlap(), 0.1f);
        });
        return out;
    };
    auto one = run(1), two = run(2), four = run(4);
    ASSERT_EQ(one.size(), two.size());
    ASSERT_EQ(one.size(), four.size());
    EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(glm::vec3)));
    EXPECT_EQ(0, std::memcmp(one.data(), four.data(), one.size() * sizeof(glm::vec3)));
}
