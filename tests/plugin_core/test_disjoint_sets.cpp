// core::DisjointSets against the connected components of the same random
// graphs found by a plain graph search.
#include "core/disjoint_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace snowfx::plugin::core {
namespace {

// Component label of every vertex (labels in order of first vertex).
std::vector<int> components(size_t n, const std::vector<std::pair<uint32_t, uint32_t>>& edges) {
    std::vector<std::vector<uint32_t>> adj(n);
    for (auto [a, b] : edges) adj[a].push_back(b), adj[b].push_back(a);
    std::vector<int> label(n, -1);
    int next = 0;
    for (size_t s = 0; s < n; ++s) {
        if (label[s] >= 0) continue;
        std::vector<uint32_t> stack{uint32_t(s)};
        label[s] = next;
        while (!stack.empty()) {
            uint32_t v = stack.back();
            stack.pop_back();
            for (uint32_t w : adj[v])
                if (label[w] < 0) label[w] = next, stack.push_back(w);
        }
        ++next;
    }
    return label;
}

TEST(DisjointSets, PartitionEqualsConnectedComponents) {
    std::mt19937_64 rng(31);
    // From no links to far more links than vertices (one giant set), including
    // self links and repeats.
    for (size_t n : {1u, 2u, 7u, 64u, 1000u})
        for (double links_per_vertex : {0.0, 0.3, 0.7, 1.0, 3.0}) {
            const size_t m = size_t(links_per_vertex * double(n));
            std::uniform_int_distribution<uint32_t> pick(0, uint32_t(n - 1));
            std::vector<std::pair<uint32_t, uint32_t>> edges;
            DisjointSets d(n);
            size_t merges = 0;
            for (size_t e = 0; e < m; ++e) {
                edges.emplace_back(pick(rng), pick(rng));
                merges += d.unite(edges.back().first, edges.back().second);
            }
            const std::vector<int> label = components(n, edges);
            const int count = n ? *std::max_element(label.begin(), label.end()) + 1 : 0;
            EXPECT_EQ(d.sets(), size_t(count)) << n << " " << m;
            EXPECT_EQ(n - merges, size_t(count)) << "unite() reports each merge once";
            for (uint32_t a = 0; a < n; a += 1 + uint32_t(n / 50))
                for (uint32_t b = 0; b < n; ++b) ASSERT_EQ(d.same(a, b), label[a] == label[b]) << a << " " << b;
        }
}

TEST(DisjointSets, UniteTwiceAndResetStartsOver) {
    DisjointSets d(4);
    EXPECT_TRUE(d.unite(0, 1));
    EXPECT_FALSE(d.unite(1, 0));
    EXPECT_TRUE(d.unite(2, 3));
    EXPECT_TRUE(d.unite(3, 0));
    EXPECT_EQ(d.sets(), 1u);
    d.reset(3);
    EXPECT_EQ(d.size(), 3u);
    EXPECT_EQ(d.sets(), 3u);
    for (uint32_t i = 0; i < 3; ++i) EXPECT_EQ(d.find(i), i);
}

}  // namespace
}  // namespace snowfx::plugin::core
