// SpatialHash::spatial_order and renumber (what the solver does to its
// active set every substep): grains renumbered in spatial order get the same
// neighbour lists and the same colour runs, grain for grain and in the
// same order, and consecutive grains are close in space.
#include "grain_scenes.h"
#include "grains/colour_schedule.h"
#include "grains/spatial_hash.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace snowfx::plugin::grains;

namespace {

// The median distance between consecutive grains of a sequence.
double median_step(const std::vector<glm::vec3>& p) {
    std::vector<double> steps;
    for (size_t i = 1; i < p.size(); ++i) steps.push_back(glm::length(p[i] - p[i - 1]));
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    return steps[steps.size() / 2];
}

void expect_renumbering_keeps_lists(const std::vector<glm::vec3>& p, float r, bool dense) {
    const std::vector<float> radii(p.size(), r);
    const float margin = 0.5f * r;
    SpatialHash hash;
    NeighbourLists before;
    find_neighbours(p, radii, margin, hash, before);
    ASSERT_EQ(hash.dense(), dense);
    ColourSchedule schedule_before;
    build_colour_schedule(hash, p, nullptr, schedule_before);

    const std::vector<uint32_t> order = hash.spatial_order();
    ASSERT_EQ(order.size(), p.size());
    std::vector<uint32_t> seen(p.size(), 0);
    for (uint32_t g : order) ASSERT_EQ(seen[g]++, 0u) << "grain " << g << " twice in the order";
    std::vector<glm::vec3> q(p.size());
    for (size_t k = 0; k < p.size(); ++k) q[k] = p[order[k]];
    hash.renumber(order);
    NeighbourLists after;
    neighbour_lists(hash, q, radii, margin, nullptr, after);
    size_t pairs = 0;
    for (size_t k = 0; k < q.size(); ++k) {
        const uint32_t g = order[k];
        ASSERT_EQ(after.offset[k + 1] - after.offset[k], before.offset[g + 1] - before.offset[g]) << "grain " << g;
        for (uint32_t a = after.offset[k], b = before.offset[g]; a < after.offset[k + 1]; ++a, ++b)
            ASSERT_EQ(order[after.list[a]], before.list[b]) << "grain " << g << ": neighbour order changed";
        pairs += after.offset[k + 1] - after.offset[k];
    }
    EXPECT_GT(pairs, p.size()) << "the cloud should have neighbours";

    // The same runs (each the same grains in the same order); only the
    // order of the runs within a colour may differ, which the sweep's
    // result does not depend on (runs of one colour do not interact).
    ColourSchedule schedule_after;
    build_colour_schedule(hash, q, nullptr, schedule_after);
    for (int c = 0; c < 8; ++c) {
        auto runs_of = [&](const ColourSchedule& cs, const std::vector<uint32_t>* names) {
            std::vector<std::vector<uint32_t>> runs;
            for (uint32_t run = cs.colour_runs[c]; run < cs.colour_runs[c + 1]; ++run) {
                runs.emplace_back();
                for (uint32_t g = cs.run_start[run]; g < cs.run_start[run + 1]; ++g)
                    runs.back().push_back(names ? (*names)[cs.grains[g]] : cs.grains[g]);
            }
            std::sort(runs.begin(), runs.end());
            return runs;
        };
        EXPECT_EQ(runs_of(schedule_after, &order), runs_of(schedule_before, nullptr)) << "colour " << c;
    }
    // Runs of one colour in order of their first grain: in spatial order
    // the sweep walks through memory.
    for (int c = 0; c < 8; ++c)
        for (uint32_t run = schedule_after.colour_runs[c] + 1; run < schedule_after.colour_runs[c + 1]; ++run)
            ASSERT_LT(schedule_after.grains[schedule_after.run_start[run - 1]],
                      schedule_after.grains[schedule_after.run_start[run]]);

    // Locality: in the random input order consecutive grains are a good
    // part of the cloud apart; in spatial order most are in one cell or in
    // adjacent cells along the curve (a cell's diagonal is 1.7 cells).
    const double input_step = median_step(p), spatial_step = median_step(q);
    std::printf("median distance between consecutive grains: input order %.4f m, spatial order %.4f m (cell %.4f m)\n",
                input_step, spatial_step, hash.cell_size());
    EXPECT_LT(spatial_step, 2.0 * hash.cell_size());
}

}  // namespace

TEST(SpatialOrder, DenseRenumberingKeepsListsAndSchedule) {
    expect_renumbering_keeps_lists(grains_test::cloud(20000, 0.17f, 7), 0.004f, true);
}

TEST(SpatialOrder, SparseRenumberingKeepsListsAndSchedule) {
    // Two clusters 100 m apart: hashed cells, several cells per bucket.
    auto p = grains_test::cloud(10000, 0.13f, 8), q = grains_test::cloud(10000, 0.13f, 9, glm::vec3(100, -40, 7));
    p.insert(p.end(), q.begin(), q.end());
    expect_renumbering_keeps_lists(p, 0.004f, false);
}
