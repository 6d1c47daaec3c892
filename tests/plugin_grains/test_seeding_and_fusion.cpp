// Seeding grains inside a level set, and re-fusing grains into a mesh.
#include "grain_scenes.h"
#include "snowfx/common/constants.h"

#include "abi/generator.h"
#include "grains/grain_fusion.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <map>

using namespace snowfx::plugin::grains;

namespace {

double signed_volume(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
    double v = 0;
    for (size_t i = 0; i < idx.size(); i += 3)
        v += glm::dot(glm::dvec3(p[idx[i]]), glm::cross(glm::dvec3(p[idx[i + 1]]), glm::dvec3(p[idx[i + 2]]))) / 6;
    return v;
}

}  // namespace

// Grains fill a sphere's level set: all lie wholly inside, and the count is
// the stratified sampling's: one uniform candidate per cell of side
// s = 2.2 r, kept when inside the sphere shrunk by r, so the expected count
// is (4/3 π (R' − r)³) / s³ (R' the faceted mesh's equivalent radius). Only
// the cells the shrunk surface cuts are random (Bernoulli, variance <= 1/4):
// σ <= √(S / s²) / 2, S = 4π (R' − r)², allowed 4 σ.
TEST(GrainSeeding, FillsALevelSetAtTheCellDensity) {
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    const float R = 0.1f, r = 0.005f;
    grains_test::icosphere(R, 4, pos, idx);
    LevelSetSdf sphere(pos, idx, 0.0025f, 4.0f);
    glm::vec3 lo, hi;
    sphere.bounds(lo, hi);
    auto grains = seed_grains(sphere, lo, hi, r, 7);
    const double Re = std::cbrt(3 * signed_volume(pos, idx) / (4 * snowfx::common::kPi)), s = kSeedSpacing * r;
    const double expected = 4.0 / 3.0 * snowfx::common::kPi * std::pow(Re - r, 3) / std::pow(s, 3);
    const double sigma = std::sqrt(4 * snowfx::common::kPi * (Re - r) * (Re - r) / (s * s)) / 2;
    std::printf("%zu grains, expected %.0f +- %.0f (1 sigma)\n", grains.size(), expected, sigma);
    EXPECT_NEAR(double(grains.size()), expected, 4 * sigma);
    for (auto& g : grains) {
        EXPECT_LE(sphere.distance(glm::vec3(g)), -r + 1e-6f);
        EXPECT_LE(glm::length(glm::vec3(g)), R - r + 0.002f);  // the true sphere, to the mesh's faceting
    }
}

// Stratified candidates may overlap; relaxing pushes them apart (and out of
// the host) without moving them far and leaves them at rest.
TEST(GrainSeeding, RelaxingRemovesTheSeedsOverlaps) {
    const float r = 0.005f;
    BoxSdf block({0, 0.05f, 0}, {0.05f, 0.05f, 0.05f});
    auto seeds = seed_grains(block, {-0.05f, 0, -0.05f}, {0.05f, 0.1f, 0.05f}, r, 5);
    std::vector<glm::vec3> p;
    std::vector<float> rad;
    for (auto& g : seeds) p.emplace_back(g), rad.push_back(g.w);
    const double before = grains_test::worst_overlap_fraction(p, rad);
    EXPECT_GT(before, 0.2) << "uniform points in cells of 2.2 r should overlap somewhere";
    SolverSettings s;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w, glm::vec3(0, -1, 0));
    const float reported = solver.relax_overlaps(4, 8);
    const double after = grains_test::worst_overlap_fraction(solver.positions(), solver.radii());
    std::printf("worst overlap: %.3f of the contact distance seeded, %.4f relaxed\n", before, after);
    EXPECT_NEAR(reported, after, 1e-5);
    EXPECT_LT(after, 0.05);
    double moved = 0;
    for (size_t i = 0; i < seeds.size(); ++i) {
        moved = std::max(moved, double(glm::length(solver.positions()[i] - glm::vec3(seeds[i]))));
        EXPECT_EQ(solver.velocities()[i], glm::vec3(0.0f));
        EXPECT_GE(solver.positions()[i].y, r * 0.99f) << "grain " << i << " in the ground";
    }
    EXPECT_LT(moved, 2 * r);
}

// The settled look: a block of seeded grains dropped on the ground keeps no
// trace of the seeding grid. For grains on a grid of period s along x the
// structure factor |Σ exp(2πi x / s)|² / N is of order N; for positions
// independent of the grid it is exponentially distributed with mean 1, so
// it exceeds 12 with probability e^-12 (per axis, x and z).
TEST(GrainSeeding, SettledGrainsShowNoSeedingGrid) {
    const float r = 0.005f, s = kSeedSpacing * r;
    BoxSdf block({0, 0.06f, 0}, {0.06f, 0.05f, 0.06f});
    auto seeds = seed_grains(block, {-0.06f, 0.01f, -0.06f}, {0.06f, 0.11f, 0.06f}, r, 9);
    SolverSettings st;
    st.damping = 1.0f;
    st.sleep_velocity = 0.005f;
    GrainSolver solver(st, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    solver.relax_overlaps(4, 8);
    for (int k = 0; k < 240; ++k) solver.substep(1.0f / 480);
    auto structure = [&](int axis) {
        double c = 0, sn = 0;
        for (auto& p : solver.positions()) {
            double a = 2 * snowfx::common::kPi * double(p[axis]) / s;
            c += std::cos(a), sn += std::sin(a);
        }
        return (c * c + sn * sn) / double(solver.size());
    };
    const double sx = structure(0), sz = structure(2);
    std::printf("%zu grains settled: structure factor at the seeding period: x %.2f, z %.2f (grid ~%zu)\n",
                solver.size(), sx, sz, solver.size());
    EXPECT_LT(sx, 12.0);
    EXPECT_LT(sz, 12.0);
}

TEST(GrainSeeding, DeterministicBySeedAndThreadCount) {
    BoxSdf box({0, 0, 0}, {0.1f, 0.05f, 0.1f});
    auto run = [&](int threads, uint64_t seed) {
        tbb::task_arena arena(threads);
        std::vector<glm::vec4> g;
        arena.execute([&] { g = seed_grains(box, {-0.1f, -0.05f, -0.1f}, {0.1f, 0.05f, 0.1f}, 0.004f, seed); });
        return g;
    };
    auto a = run(1, 3), b = run(2, 3), c = run(2, 4);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)));
    // The seed moves the samples (and with them which cells keep one).
    EXPECT_TRUE(a.size() != c.size() || std::memcmp(a.data(), c.data(), a.size() * sizeof(glm::vec4)) != 0);
}

TEST(GrainSeeding, RejectsBadRadius) {
    BoxSdf box({0, 0, 0}, {0.1f, 0.1f, 0.1f});
    for (float r : {0.0f, -0.01f, std::nanf("")}) {
        try {
            seed_grains(box, glm::vec3(-0.1f), glm::vec3(0.1f), r, 1);
            ADD_FAILURE() << "radius " << r << " accepted";
        } catch (const snowfx::plugin::InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("grain_radius"), std::string::npos) << e.what();
        }
    }
}

// Fusing a ball of grains gives a closed, outward-wound surface enclosing
// about the ball's volume. The grains touch on a cubic grid of spacing 2 r,
// as dense as settled snow locally: the closing by one radius fills its
// voids (largest inscribed sphere (√3 − 1) r). A loose fill (the seeds
// before settling, packing 0.39) has voids wider than that, which stay
// bubbles inside the fused mesh.
TEST(GrainFusion, FusedBallIsClosedOutwardAndOfTheRightSize) {
    const float r = 0.005f;
    std::vector<glm::vec4> grains;
    for (int x = -8; x <= 8; ++x)
        for (int y = -8; y <= 8; ++y)
            for (int z = -8; z <= 8; ++z) {
                glm::vec3 p = glm::vec3(x, y, z) * (2 * r) + glm::vec3(0.1f, 0.3f, 0.7f) * r;
                if (glm::length(p) < 0.04f) grains.emplace_back(p, r);
            }
    PlaneSdf floor(glm::vec3(0, 1, 0), -0.1f);
    FusedMesh m = fuse_grains(grains, 0.5f * r, r, &floor);
    ASSERT_GT(m.indices.size(), 300u);
    double vol = signed_volume(m.positions, m.indices);
    // The envelope of the grains: the ball of grain centres (radius ~0.04 − r
    // to 0.04) grown by r, within the closing's rounding.
    const double lo = 4.0 / 3.0 * snowfx::common::kPi * std::pow(0.04 - 1.1 * r, 3), hi = 4.0 / 3.0 * snowfx::common::kPi * std::pow(0.04 + 1.5 * r, 3);
    EXPECT_GT(vol, lo);
    EXPECT_LT(vol, hi);
    size_t outward = 0;
    for (size_t i = 0; i < m.positions.size(); ++i) outward += glm::dot(m.normals[i], m.positions[i]) > 0;
    EXPECT_GT(double(outward), 0.99 * double(m.positions.size()));
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(m.snow_depth[i], m.positions[i].y + 0.1f, 1e-4f);
}
