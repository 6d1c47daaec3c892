// group_lanes (the wavefront's counting sort of lanes by light or material)
// against its definition: lane j's place is the count of lanes in lower
// groups plus the count of earlier lanes in its own group (stable), and
// group k's places end at the count of lanes in groups <= k. Every group
// count from 0 (one group) to 12, batch sizes around the SIMD widths and
// the tile's 256, keys random, all in one group, sorted, reversed, and in the last group only.
#include "render/integrator/lane_groups.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace snowfx::render;

namespace {

void expect_counting_sort(const std::vector<int>& group, size_t n_groups, const char* what) {
    std::vector<int> slot, end;
    group_lanes(group, n_groups, &slot, &end);
    const size_t n = group.size();
    ASSERT_EQ(slot.size(), n) << what;
    ASSERT_EQ(end.size(), n_groups + 2) << what;
    std::vector<int> below(n_groups + 2, 0);  // below[k]: lanes in groups < k
    for (int g : group) ++below[size_t(g) + 1];
    for (size_t k = 1; k < below.size(); ++k) below[k] += below[k - 1];
    std::vector<int> seen(n_groups + 1, 0);
    for (size_t j = 0; j < n; ++j) {
        const size_t g = size_t(group[j]);
        ASSERT_EQ(slot[j], below[g] + seen[g]++) << what << ": lane " << j << " of " << n << ", " << n_groups
                                                 << " groups";
    }
    for (size_t k = 0; k <= n_groups; ++k)
        ASSERT_EQ(end[k], below[k + 1]) << what << ": end of group " << k << " of " << n_groups;
    ASSERT_EQ(end[n_groups + 1], int(n)) << what;
}

}  // namespace

TEST(LaneGroups, IsAStableCountingSortForEveryGroupCountAndBatchSize) {
    std::mt19937 rng(7);
    int cases = 0;
    for (size_t n_groups = 0; n_groups <= 12; ++n_groups)
        for (size_t n : {0, 1, 7, 8, 9, 31, 255, 256, 257, 1000}) {
            std::uniform_int_distribution<int> key(0, int(n_groups));
            std::vector<int> g(n);
            for (int& v : g) v = key(rng);
            expect_counting_sort(g, n_groups, "random");
            std::vector<int> one(n, int(n_groups / 2));
            expect_counting_sort(one, n_groups, "one group");
            std::vector<int> last(n, int(n_groups));
            expect_counting_sort(last, n_groups, "last group only");
            std::vector<int> sorted(n), reversed(n);
            for (size_t j = 0; j < n; ++j) {
                sorted[j] = int(j * (n_groups + 1) / std::max<size_t>(n, 1));
                reversed[n - 1 - j] = sorted[j];
            }
            expect_counting_sort(sorted, n_groups, "sorted");
            expect_counting_sort(reversed, n_groups, "reversed");
            cases += 5;
        }
    EXPECT_EQ(cases, 13 * 10 * 5);
}
