// Starting a seeded fill at rest (grains/grain_start.h): the compaction
// keeps every grain in its column at the settled packing, only grains buried
// under a column on a face the preset holds start asleep, the result does
// not depend on the thread count, and a layer started so settles to the
// same surface as the loose fill, at less cost.
#include "grain_scenes.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/grains_generator.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.005f;

// A horizontal layer of the region: 12 r thick, 40 r square, its floor at
// `at` (a level-set-like exact box distance).
BoxSdf layer(const glm::vec3& at) { return BoxSdf(at + glm::vec3(0, 6 * kR, 0), glm::vec3(20 * kR, 6 * kR, 20 * kR)); }

// Where in the world the cases sit: the origin and 1e4 m away on every axis.
const glm::vec3 kPlaces[] = {glm::vec3(0.0f), glm::vec3(1e4f, 0, 0), glm::vec3(0, 1e4f, 0), glm::vec3(0, 0, -1e4f)};

}  // namespace

// Every grain stays in its column (x, z unchanged), stands on the floor,
// fills only the lowest kSeedPacking / packing of the layer, and the count
// is the seeding's. Packing: the grains' volume over the span of their
// centres; the stratified count's scatter is far under 1 % (one candidate
// per cell), the cells cut by the region's boundary a few percent: 5 %
// allowed.
TEST(GrainStart, CompactionKeepsEachGrainInItsColumnAtThePacking) {
    for (const glm::vec3& at : kPlaces) {
        const BoxSdf region = layer(at);
        const glm::vec3 lo = at - glm::vec3(21 * kR, 0, 21 * kR), hi = at + glm::vec3(21 * kR, 13 * kR, 21 * kR);
        const auto loose = seed_grains(region, lo, hi, kR, 7);
        auto dense = loose;
        const PlaneSdf ground(glm::vec3(0, 1, 0), at.y);
        const auto columns = compact_seeds(region, &ground, dense, kStartPacking);
        ASSERT_EQ(dense.size(), loose.size());
        ASSERT_GT(dense.size(), 1000u);
        const float f = kSeedPacking / kStartPacking;
        // The fill's centres span [floor + r, top - r]; scaled by f.
        const float top = at.y + kR + f * (12 * kR - 2 * kR) + kR;
        const float ulp = std::max(1e-6f, 2 * std::abs(at.y) * 1.2e-7f);
        for (size_t i = 0; i < dense.size(); ++i) {
            ASSERT_TRUE(columns[i].closed) << "grain " << i << " at " << at.x << "," << at.y << "," << at.z;
            EXPECT_EQ(dense[i].x, loose[i].x);
            EXPECT_EQ(dense[i].z, loose[i].z);
            EXPECT_LE(dense[i].y, loose[i].y);
            EXPECT_GE(dense[i].y, at.y + kR - 0.06f * kR - ulp);  // the trace ends within 0.05 r of the floor
            EXPECT_LE(dense[i].y, top - kR + ulp);
            EXPECT_NEAR(columns[i].floor_slope, 0.0f, 0.05f);
        }
        // Packing as the seeding counts it: over the span of the centres
        // (the region shrunk by r: 38 r square, f times 10 r tall).
        const double volume = double(dense.size()) * 4.0 / 3.0 * 3.14159265 * kR * kR * kR;
        const double slab = 38.0 * kR * 38.0 * kR * (f * 10 * kR);
        EXPECT_NEAR(volume / slab, kStartPacking, 0.05 * kStartPacking) << at.x << "," << at.y << "," << at.z;
    }
}

// On a face the layer holds (10°) the grains 3 r or more under the
// compacted surface start asleep and none nearer the surface; on faces it
// cannot hold (40°, steeper than atan μs = 35°; 60°) none does. The slab
// tilts down toward +x, at the origin and 1e4 m away.
TEST(GrainStart, OnlyGrainsBuriedOnAFaceThatHoldsStartAsleep) {
    // The tilted slab, shifted to `at`; its normal the distance's gradient
    // (central differences), so a side face reads as steep.
    struct Shifted final : HostSdf {
        grains_test::SlabSdf slab;
        glm::vec3 at;
        Shifted(const grains_test::SlabSdf& s, glm::vec3 a) : slab(s), at(a) {}
        float distance(const glm::vec3& p) const override { return slab.distance(p - at); }
        glm::vec3 normal(const glm::vec3& p) const override {
            const float e = 0.01f * kR;
            const glm::vec3 q = p - at;
            glm::vec3 g(slab.distance(q + glm::vec3(e, 0, 0)) - slab.distance(q - glm::vec3(e, 0, 0)),
                        slab.distance(q + glm::vec3(0, e, 0)) - slab.distance(q - glm::vec3(0, e, 0)),
                        slab.distance(q + glm::vec3(0, 0, e)) - slab.distance(q - glm::vec3(0, 0, e)));
            return glm::length(g) > 0 ? glm::normalize(g) : g;
        }
    };
    const SolverSettings s = default_settings();
    for (const glm::vec3& at : kPlaces)
        for (float deg : {10.0f, 40.0f, 60.0f}) {
            const float a = glm::radians(deg);
            const glm::vec3 n(-std::sin(a), std::cos(a), 0), along(std::cos(a), std::sin(a), 0);
            // The region is the slab 0 < (p - at)·n < 12 r on the plane host.
            const Shifted region(grains_test::SlabSdf(n, along, 12 * kR, 20 * kR), at);
            const glm::vec3 lo = at - glm::vec3(40 * kR), hi = at + glm::vec3(40 * kR);
            auto seeds = seed_grains(region, lo, hi, kR, 3);
            ASSERT_GT(seeds.size(), 500u);
            const auto host = std::make_shared<PlaneSdf>(n, glm::dot(n, at));
            const auto columns = compact_seeds(region, host.get(), seeds, kStartPacking);
            GrainSolver solver(s, host);
            for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
            solver.relax_overlaps(64, 8);
            const StartAtRest start = start_at_rest(solver, columns, kStartPacking, kBuriedDepth, kBuriedSlope);
            const size_t asleep = start.asleep;
            const float f = kSeedPacking / kStartPacking;
            for (size_t i = 0; i < solver.size(); ++i) {
                if (!solver.asleep()[i]) continue;
                // Depth under the compacted surface, along the vertical.
                const SeedColumn& c = columns[i];
                const float surface = c.floor + kR + f * std::max(0.0f, c.top - c.floor - 2 * kR) + kR;
                EXPECT_GE(surface - solver.positions()[i].y, kBuriedDepth * kR) << deg << " deg, grain " << i;
                EXPECT_LE(c.floor_slope, kBuriedSlope) << deg << " deg, grain " << i;
            }
            if (deg > 35) {
                EXPECT_EQ(asleep, 0u) << deg << " deg at " << at.x << "," << at.y << "," << at.z;
                EXPECT_EQ(start.credited, 0u) << deg << " deg at " << at.x << "," << at.y << "," << at.z;
            } else {
                // Every other grain whose column stands on the 10° face
                // starts with a full clock (the slab's edge columns stand
                // on its steep side faces and do not).
                size_t on_face = 0;
                for (const SeedColumn& c : columns) on_face += c.closed && c.floor_slope <= kBuriedSlope;
                EXPECT_EQ(start.asleep + start.credited, on_face) << at.x << "," << at.y << "," << at.z;
                EXPECT_GT(on_face, solver.size() * 9 / 10) << at.x << "," << at.y << "," << at.z;
                // The interior columns are about 12 r f + 2 r tall: a
                // third or more of their grains lie 3 r under the top.
                EXPECT_GT(asleep, solver.size() / 5) << deg << " deg at " << at.x << "," << at.y << "," << at.z;
            }
        }
}

// The compaction and the sleepers are the same on 1 and 2 threads.
TEST(GrainStart, TheStartIsTheSameOnAnyThreadCount) {
    const BoxSdf region = layer(glm::vec3(3, 0.5f, -2));
    const glm::vec3 lo(3 - 21 * kR, 0.5f, -2 - 21 * kR), hi(3 + 21 * kR, 0.5f + 13 * kR, -2 + 21 * kR);
    std::vector<std::vector<glm::vec3>> x;
    std::vector<std::vector<uint8_t>> asleep;
    for (int threads : {1, 2}) {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, size_t(threads));
        auto seeds = seed_grains(region, lo, hi, kR, 5);
        const auto host = std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.5f);
        const auto columns = compact_seeds(region, host.get(), seeds, kStartPacking);
        GrainSolver solver(default_settings(), host);
        for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
        solver.relax_overlaps(64, 8);
        start_at_rest(solver, columns, kStartPacking, kBuriedDepth, kBuriedSlope);
        for (int k = 0; k < 40; ++k) solver.substep(1.0f / 480);
        x.push_back(solver.positions());
        asleep.push_back(solver.asleep());
    }
    ASSERT_EQ(x[0].size(), x[1].size());
    for (size_t i = 0; i < x[0].size(); ++i) ASSERT_EQ(x[0][i], x[1][i]) << "grain " << i;
    EXPECT_EQ(asleep[0], asleep[1]);
}

namespace {

// The settled surface of a layer on the ground: mean and standard error of
// the highest grain top per 2 r cell over the middle 20 r square (the
// layer's edges spill and are left out).
struct Surface {
    double mean = 0, se = 0;
    size_t asleep_substeps = 0, active = 0;  // grain-substeps the solve worked on
};

Surface settle_layer(const glm::vec3& at, bool rest, bool credit = true) {
    const BoxSdf region = layer(at);
    const glm::vec3 lo = at - glm::vec3(21 * kR, 0, 21 * kR), hi = at + glm::vec3(21 * kR, 13 * kR, 21 * kR);
    auto seeds = seed_grains(region, lo, hi, kR, 11);
    const auto host = std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), at.y);
    std::vector<SeedColumn> columns;
    if (rest) columns = compact_seeds(region, host.get(), seeds, kStartPacking);
    GrainSolver solver(default_settings(), host);
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    solver.relax_overlaps(64, 8);
    if (rest) start_at_rest(solver, columns, kStartPacking, kBuriedDepth, kBuriedSlope, credit);
    Surface out;
    for (int k = 0; k < 480; ++k) {  // 1 s
        const SubstepStats st = solver.substep(1.0f / 480);
        out.active += st.active;
        if (st.sleeping >= solver.size()) break;
    }
    std::map<std::pair<int, int>, float> top;
    for (size_t i = 0; i < solver.size(); ++i) {
        const glm::vec3 p = solver.positions()[i] - at;
        if (std::abs(p.x) >= 10 * kR || std::abs(p.z) >= 10 * kR) continue;
        const auto key = std::make_pair(int(std::floor(p.x / (2 * kR))), int(std::floor(p.z / (2 * kR))));
        auto it = top.find(key);
        if (it == top.end()) top.emplace(key, p.y + kR); else it->second = std::max(it->second, p.y + kR);
    }
    double s = 0, s2 = 0;
    for (auto& [k, y] : top) s += y, s2 += double(y) * y;
    const double n = double(top.size());
    out.mean = s / n;
    out.se = std::sqrt(std::max(0.0, s2 / n - out.mean * out.mean) / (n - 1));
    return out;
}

}  // namespace

// A layer started at rest settles to the surface the loose fill settles to
// (the same grains), and the solve works on fewer grains on the way.
// Tolerance: half a radius (below the fusion's resolution: the fused mesh
// closes the grains by one radius) plus three standard errors of the
// difference of the two mean surfaces (cell-to-cell scatter). Measured:
// 7.79 ± 0.13 r loose against 8.12 ± 0.11 r at rest (origin), 8.15 ± 0.15
// against 8.31 ± 0.10 r (1e4 m); the grain-substeps in the solve 0.57 and
// 0.54 of the loose start's.
TEST(GrainStart, ALayerStartedAtRestSettlesToTheLooseFillsSurface) {
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1e4f, 0, 0), glm::vec3(0, 0, -1e4f)}) {
        const Surface loose = settle_layer(at, false);
        for (bool credit : {false, true}) {
            const Surface rest = settle_layer(at, true, credit);
            const double se = std::hypot(loose.se, rest.se);
            EXPECT_NEAR(rest.mean, loose.mean, 0.5 * kR + 3 * se)
                << "at " << at.x << "," << at.z << (credit ? " (top credited)" : "") << ": loose surface "
                << loose.mean / kR << " r, rest " << rest.mean / kR << " r";
            EXPECT_LT(double(rest.active), 0.8 * double(loose.active)) << "at " << at.x << "," << at.z;
        }
    }
}

// The credit leaves the decision to the solver's sleep rule: on the ground,
// a credited grain resting on the layer sleeps at the end of its first
// substep; one credited in the air (touching nothing) does not, and falls;
// a grain not credited waits out the sleep time. At the origin and 1e4 m.
TEST(GrainStart, ACreditedGrainSleepsAtItsFirstSubstepOnlyInContact) {
    for (const glm::vec3& at : kPlaces) {
        const glm::vec3 base = at;
        const auto host = std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), at.y);
        GrainSolver solver(default_settings(), host);
        solver.add_grain(base + glm::vec3(0, kR, 0), kR);            // on the ground
        solver.add_grain(base + glm::vec3(0, 3 * kR, 0), kR);        // on the first
        solver.add_grain(base + glm::vec3(10 * kR, 4 * kR, 0), kR);  // 3 r above the ground: in the air
        solver.add_grain(base + glm::vec3(-10 * kR, kR, 0), kR);     // on the ground, not credited
        std::vector<SeedColumn> columns(4);
        for (int k = 0; k < 3; ++k) columns[k].closed = true, columns[k].floor = at.y, columns[k].top = at.y + 40 * kR;
        // Nothing buried: the column tops are far above every grain but the
        // depth asked for is beyond them.
        const StartAtRest start = start_at_rest(solver, columns, kStartPacking, 1e3f, kBuriedSlope);
        EXPECT_EQ(start.asleep, 0u);
        EXPECT_EQ(start.credited, 3u);
        solver.substep(1.0f / 480);
        EXPECT_EQ(solver.asleep()[0], 1) << at.x << "," << at.y << "," << at.z;
        EXPECT_EQ(solver.asleep()[1], 1) << at.x << "," << at.y << "," << at.z;
        EXPECT_EQ(solver.asleep()[2], 0) << at.x << "," << at.y << "," << at.z;
        EXPECT_EQ(solver.asleep()[3], 0) << at.x << "," << at.y << "," << at.z;
        for (int k = 0; k < 60; ++k) solver.substep(1.0f / 480);
        // The one in the air fell onto the ground (2 r down) and is still
        // waiting out its clock, as is the one not credited.
        // (Float spacing at 1e4 m is about 1 mm: two of them allowed.)
        EXPECT_NEAR(solver.positions()[2].y - at.y, kR, 0.05f * kR + 2 * std::abs(at.y) * 1.2e-7f);
        EXPECT_EQ(solver.asleep()[2], 0);
        EXPECT_EQ(solver.asleep()[3], 0);
    }
}
