// The neighbour search against brute force, on a compact cloud (dense grid
// of cells) and on a sparse one (hashed cells), and independent of the
// thread count.
#include "grain_scenes.h"
#include "grains/spatial_hash.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <set>

using namespace snowfx::plugin::grains;

namespace {

void expect_matches_brute_force(const std::vector<glm::vec3>& p, const std::vector<float>& r, float margin,
                                bool dense) {
    SpatialHash hash;
    NeighbourLists nl;
    find_neighbours(p, r, margin, hash, nl);
    EXPECT_EQ(hash.dense(), dense);
    ASSERT_EQ(nl.offset.size(), p.size() + 1);
    size_t pairs = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        std::set<uint32_t> expected, got(nl.list.begin() + nl.offset[i], nl.list.begin() + nl.offset[i + 1]);
        for (size_t j = 0; j < p.size(); ++j) {
            float reach = r[i] + r[j] + margin;
            if (j != i && glm::dot(p[i] - p[j], p[i] - p[j]) < reach * reach) expected.insert(uint32_t(j));
        }
        ASSERT_EQ(got.size(), nl.offset[i + 1] - nl.offset[i]) << "duplicate neighbour of " << i;
        ASSERT_EQ(got, expected) << "grain " << i;
        pairs += expected.size();
    }
    EXPECT_GT(pairs, p.size()) << "the cloud should have neighbours";
}

}  // namespace

TEST(SpatialHash, CompactCloudMatchesBruteForce) {
    auto p = grains_test::cloud(3000, 0.3f, 1);
    std::vector<float> r(p.size());
    for (size_t i = 0; i < r.size(); ++i) r[i] = 0.004f + 0.004f * grains_test::unit(99 + i);  // polydisperse
    expect_matches_brute_force(p, r, 0.002f, true);
}

TEST(SpatialHash, SparseCloudMatchesBruteForce) {
    // Two clusters 100 m apart: the box of cells is far too big for a dense grid.
    auto p = grains_test::cloud(1500, 0.2f, 2), q = grains_test::cloud(1500, 0.2f, 3, glm::vec3(100, -40, 7));
    p.insert(p.end(), q.begin(), q.end());
    std::vector<float> r(p.size(), 0.006f);
    expect_matches_brute_force(p, r, 0.003f, false);
}

TEST(SpatialHash, ListsDoNotDependOnThreadCount) {
    auto p = grains_test::cloud(20000, 0.5f, 4);
    std::vector<float> r(p.size(), 0.005f);
    auto lists = [&](int threads) {
        NeighbourLists nl;
        tbb::task_arena(threads).execute([&] {
            SpatialHash h;
            find_neighbours(p, r, 0.002f, h, nl);
        });
        return nl;
    };
    auto a = lists(1), b = lists(3);
    EXPECT_EQ(a.offset, b.offset);
    EXPECT_EQ(a.list, b.list);
}
