// Disjoint sets over 0..n-1 (union-find): the pieces of a relation given one
// link at a time, e.g. the fans of triangles around a vertex (two triangles
// sharing an edge through it are linked). Path halving in find() and union by
// size keep both operations near constant amortised time (Tarjan 1975,
// "Efficiency of a good but not linear set union algorithm", J. ACM 22(2)).
//
// Which element represents a set is an implementation detail: callers rely on
// the partition only (same(), or the first element met of each set).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace snowfx::plugin::core {

class DisjointSets {
public:
    explicit DisjointSets(size_t n = 0) { reset(n); }

    // n singletons again (keeps the storage: reuse one object in a loop).
    void reset(size_t n) {
        parent_.resize(n);
        std::iota(parent_.begin(), parent_.end(), uint32_t(0));
        size_.assign(n, 1);
        sets_ = n;
    }

    // The representative of i's set.
    uint32_t find(uint32_t i) {
        while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
        return i;
    }

    // Merges the sets of a and b; false when they were one set already.
    bool unite(uint32_t a, uint32_t b) {
        a = find(a), b = find(b);
        if (a == b) return false;
        if (size_[a] < size_[b]) std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
        --sets_;
        return true;
    }

    bool same(uint32_t a, uint32_t b) { return find(a) == find(b); }
    size_t size() const { return parent_.size(); }  // elements
    size_t sets() const { return sets_; }           // disjoint sets among them

private:
    std::vector<uint32_t> parent_, size_;
    size_t sets_ = 0;
};

}  // namespace snowfx::plugin::core
