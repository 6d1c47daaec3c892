// Gauss–Seidel per colour (pbd_gauss_seidel.cpp, colour_schedule.h): the
// schedule's independence, which makes the parallel sweep deterministic, and
// momentum conservation, which the per-grain sweep only has because each
// grain leaves its partners their share of every pair correction.
#include "grains/colour_schedule.h"
#include "grains/pbd_solver.h"
#include "grains/spatial_hash.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

// Deterministic points in a box.
std::vector<glm::vec3> cloud(size_t n, float side, uint64_t seed) {
    std::vector<glm::vec3> p(n);
    uint64_t h = seed;
    auto next = [&] {
        h = h * 6364136223846793005ull + 1442695040888963407ull;
        return float(h >> 40) / float(1u << 24);
    };
    for (auto& q : p) q = glm::vec3(next(), next(), next()) * side;
    return p;
}

void check_schedule(const std::vector<glm::vec3>& p, float cell) {
    SpatialHash hash;
    hash.build(p, cell);
    std::vector<uint8_t> include(p.size());
    for (size_t i = 0; i < p.size(); ++i) include[i] = i % 5 != 0;  // some grains left out
    ColourSchedule cs;
    build_colour_schedule(hash, p, include.data(), cs);
    // Every included grain exactly once, none of the others.
    std::vector<int> seen(p.size(), 0);
    for (uint32_t g : cs.grains) ++seen[g];
    for (size_t i = 0; i < p.size(); ++i) ASSERT_EQ(seen[i], include[i] ? 1 : 0) << "grain " << i;
    // Within a colour, grains of different runs are never within one cell
    // size of each other (so never neighbours), and runs are in index order.
    for (uint32_t r = 0; r + 1 < cs.run_start.size(); ++r)
        for (uint32_t g = cs.run_start[r] + 1; g < cs.run_start[r + 1]; ++g) EXPECT_LT(cs.grains[g - 1], cs.grains[g]);
    for (int c = 0; c < 8; ++c)
        for (uint32_t r = cs.colour_runs[c]; r < cs.colour_runs[c + 1]; ++r)
            for (uint32_t g = cs.run_start[r]; g < cs.run_start[r + 1]; ++g)
                for (uint32_t r2 = cs.colour_runs[c]; r2 < cs.colour_runs[c + 1]; ++r2) {
                    if (r2 == r) continue;
                    for (uint32_t g2 = cs.run_start[r2]; g2 < cs.run_start[r2 + 1]; ++g2)
                        ASSERT_GE(glm::length(p[cs.grains[g]] - p[cs.grains[g2]]), cell)
                            << "colour " << c << ": runs " << r << " and " << r2 << " are neighbours";
                }
}

// The free-floating block: grains on a lattice squeezed by 1 %, so every
// contact overlaps, with friction and cohesion; no gravity, no host.
glm::vec3 net_velocity(bool gauss_seidel, float* speed_sum) {
    SolverSettings s;
    s.gravity = glm::vec3(0.0f);
    s.static_friction = s.kinetic_friction = 0.3f;
    s.cohesion = 0.2f;
    s.gauss_seidel = gauss_seidel;
    GrainSolver solver(s, nullptr);
    const float r = 0.01f;
    for (int y = 0; y < 12; ++y)
        for (int z = 0; z < 6; ++z)
            for (int x = 0; x < 3; ++x)
                solver.add_grain(0.99f * glm::vec3((2 * x + (y % 2)) * r, r + y * std::sqrt(3.0f) * r, 2 * z * r), r);
    for (int k = 0; k < 50; ++k) solver.substep(1.0f / 400);
    glm::vec3 p(0.0f);
    *speed_sum = 0;
    for (auto& v : solver.velocities()) p += v, *speed_sum += glm::length(v);  // equal masses
    return p;
}

}  // namespace

TEST(ColourSchedule, EveryGrainOnceAndSameColourRunsNeverNeighbour) {
    check_schedule(cloud(1500, 0.2f, 3), 0.025f);  // dense grid
    // Sparse: a few far-apart clusters, so the hash falls back to buckets.
    std::vector<glm::vec3> sparse;
    for (int c = 0; c < 6; ++c)
        for (auto& q : cloud(150, 0.05f, 10 + c)) sparse.push_back(q + glm::vec3(float(c) * 40.0f, 0, 0));
    SpatialHash probe;
    probe.build(sparse, 0.0125f);
    ASSERT_FALSE(probe.dense()) << "the sparse case must exercise the hashed buckets";
    check_schedule(sparse, 0.0125f);
}

// Exact up to rounding for Gauss–Seidel. (Jacobi with averaging is not
// exact: the two ends of a contact divide their shares by their own contact
// counts; measured here |sum v| / sum |v| = 2e-3.)
TEST(GaussSeidel, PairCorrectionsConserveMomentum) {
    float speeds = 0;
    const glm::vec3 p = net_velocity(true, &speeds);
    std::printf("|sum v| %.3g m/s, sum |v| %.3g m/s\n", glm::length(p), speeds);
    ASSERT_GT(speeds, 0.1f) << "the squeezed block must push itself apart";
    // Per-grain shares without the partners' reactions gave
    // |sum v| / sum |v| = 0.6 here; with them, 4e-6.
    EXPECT_LT(glm::length(p), 1e-4f * speeds);
}
