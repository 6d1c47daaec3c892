// Seeding grains inside a level set, and re-fusing grains into a mesh.
#include "grain_scenes.h"

#include "abi/generator.h"
#include "grains/grain_fusion.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <map>

using namespace snowfx::grains;

namespace {

double signed_volume(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
    double v = 0;
    for (size_t i = 0; i < idx.size(); i += 3)
        v += glm::dot(glm::dvec3(p[idx[i]]), glm::cross(glm::dvec3(p[idx[i + 1]]), glm::dvec3(p[idx[i + 2]]))) / 6;
    return v;
}

}  // namespace

// Grains fill a sphere's level set: all lie wholly inside, none overlap, and
// the count is the lattice's: the sites of spacing 2.2 r inside the sphere
// shrunk by r, i.e. (4/3 π (R − r)³) / (2.2 r)³ up to the lattice's surface
// fluctuation (a few per cent of the count for this size).
TEST(GrainSeeding, FillsALevelSetAtTheLatticeDensity) {
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    const float R = 0.1f, r = 0.005f;
    grains_test::icosphere(R, 4, pos, idx);
    LevelSetSdf sphere(pos, idx, 0.0025f, 4.0f);
    glm::vec3 lo, hi;
    sphere.bounds(lo, hi);
    auto grains = seed_grains(sphere, lo, hi, r, 7);
    const double expected = 4.0 / 3.0 * M_PI * std::pow(R - r, 3) / std::pow(2.2 * r, 3);
    EXPECT_NEAR(double(grains.size()), expected, 0.03 * expected);
    std::vector<glm::vec3> p;
    std::vector<float> rad;
    for (auto& g : grains) {
        EXPECT_LE(sphere.distance(glm::vec3(g)), -r + 1e-6f);
        EXPECT_LE(glm::length(glm::vec3(g)), R - r + 0.002f);  // the true sphere, to the mesh's faceting
        p.emplace_back(g), rad.push_back(g.w);
    }
    EXPECT_LE(grains_test::worst_overlap_fraction(p, rad), 0.0);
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
    ASSERT_EQ(a.size(), c.size());
    EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(glm::vec4)));  // the seed moves the jitter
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
// about the ball's volume (a closing by one radius fills the seeding
// lattice's voids, whose largest inscribed sphere has radius 0.9 r).
TEST(GrainFusion, FusedBallIsClosedOutwardAndOfTheRightSize) {
    BoxSdf box({0, 0, 0}, glm::vec3(0.05f));
    const float r = 0.005f;
    std::vector<glm::vec4> grains;
    for (auto& g : seed_grains(box, glm::vec3(-0.05f), glm::vec3(0.05f), r, 1))
        if (glm::length(glm::vec3(g)) < 0.04f) grains.push_back(g);
    PlaneSdf floor(glm::vec3(0, 1, 0), -0.1f);
    FusedMesh m = fuse_grains(grains, 0.5f * r, r, &floor);
    ASSERT_GT(m.indices.size(), 300u);
    double vol = signed_volume(m.positions, m.indices);
    // The envelope of the grains: the ball of grain centres (radius ~0.04 − r
    // to 0.04) grown by r, within the closing's rounding.
    const double lo = 4.0 / 3.0 * M_PI * std::pow(0.04 - 1.1 * r, 3), hi = 4.0 / 3.0 * M_PI * std::pow(0.04 + 1.5 * r, 3);
    EXPECT_GT(vol, lo);
    EXPECT_LT(vol, hi);
    size_t outward = 0;
    for (size_t i = 0; i < m.positions.size(); ++i) outward += glm::dot(m.normals[i], m.positions[i]) > 0;
    EXPECT_GT(double(outward), 0.99 * double(m.positions.size()));
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(m.snow_depth[i], m.positions[i].y + 0.1f, 1e-4f);
}
