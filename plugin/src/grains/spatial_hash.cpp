// Grid build (counting sort over cell keys) and neighbour lists.
#include "grains/spatial_hash.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <limits>
#include <utility>

namespace snowfx::plugin::grains {

void SpatialHash::build(const std::vector<glm::vec3>& positions, float cell_size) {
    cell_ = cell_size;
    inv_cell_ = 1.0f / cell_size;
    const size_t n = positions.size();
    glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
    for (auto& p : positions) {
        glm::ivec3 c = cell(p);
        lo = glm::min(lo, c), hi = glm::max(hi, c);
    }
    // Dense when the box of cells is at most a few cells per grain.
    const double cells = n ? double(hi.x - lo.x + 1) * double(hi.y - lo.y + 1) * double(hi.z - lo.z + 1) : 0.0;
    dense_ = cells <= 8.0 * double(n) + 4096.0;
    size_t keys;
    if (dense_) {
        lo_ = lo;
        dim_ = n ? hi - lo + 1 : glm::ivec3(0);
        keys = size_t(cells);
    } else {
        uint32_t buckets = 1024;
        while (buckets < 2 * n) buckets <<= 1;
        mask_ = buckets - 1;
        keys = buckets;
    }
    key_.resize(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            glm::ivec3 c = cell(positions[i]);
            if (dense_) {
                glm::ivec3 q = c - lo_;
                key_[i] = (uint32_t(q.z) * uint32_t(dim_.y) + uint32_t(q.y)) * uint32_t(dim_.x) + uint32_t(q.x);
            } else {
                key_[i] = bucket(c.x, c.y, c.z);
            }
        }
    });
    // Counting sort (sequential and stable: indices stay increasing per key).
    start_.assign(keys + 1, 0);
    for (size_t i = 0; i < n; ++i) ++start_[key_[i] + 1];
    for (size_t b = 0; b < keys; ++b) start_[b + 1] += start_[b];
    sorted_.resize(n);
    for (size_t i = 0; i < n; ++i) sorted_[start_[key_[i]]++] = uint32_t(i);
    // start_[k] now holds the end of key k: shift back by one key.
    for (size_t b = keys; b > 0; --b) start_[b] = start_[b - 1];
    start_[0] = 0;
    if (!dense_) {
        slot_cell_.resize(n);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t s = r.begin(); s < r.end(); ++s) slot_cell_[s] = cell(positions[sorted_[s]]);
        });
    }
}

void SpatialHash::pack(const std::vector<glm::vec3>& positions, const std::vector<float>& radii) {
    packed_.resize(sorted_.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, sorted_.size(), 8192), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t s = r.begin(); s < r.end(); ++s) packed_[s] = glm::vec4(positions[sorted_[s]], radii[sorted_[s]]);
    });
}

namespace {

// Interleaves the low 21 bits of v with two zero bits after each.
uint64_t spread3(uint32_t v) {
    uint64_t x = v & 0x1fffffu;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

}  // namespace

std::vector<uint32_t> SpatialHash::spatial_order() const {
    // Dense: the keys are the cells in row order already, and a colour's
    // cells every other one along a row, which streams through memory (a
    // Morton curve spreads them 8 cells apart).
    if (dense_) return sorted_;
    const size_t n = sorted_.size();
    // Per slot its cell's Morton code (relative to the lowest cell, so the
    // codes of a box of cells are non-negative), then a sort by (code, slot):
    // a cell's slots are consecutive in increasing grain index already.
    glm::ivec3 lo(std::numeric_limits<int>::max());
    for (const glm::ivec3& c : slot_cell_) lo = glm::min(lo, c);
    std::vector<std::pair<uint64_t, uint32_t>> code(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t s = r.begin(); s < r.end(); ++s) {
            const glm::ivec3 c = slot_cell_[s] - lo;
            code[s] = {spread3(uint32_t(c.x)) | spread3(uint32_t(c.y)) << 1 | spread3(uint32_t(c.z)) << 2,
                       uint32_t(s)};
        }
    });
    // Distinct pairs: one result whatever the thread count.
    tbb::parallel_sort(code.begin(), code.end());
    std::vector<uint32_t> order(n);
    for (size_t t = 0; t < n; ++t) order[t] = sorted_[code[t].second];
    return order;
}

void SpatialHash::renumber(const std::vector<uint32_t>& order) {
    std::vector<uint32_t> new_index(order.size());
    for (size_t k = 0; k < order.size(); ++k) new_index[order[k]] = uint32_t(k);
    for (auto& g : sorted_) g = new_index[g];
    std::vector<uint32_t> key(key_.size());
    for (size_t i = 0; i < key_.size(); ++i) key[new_index[i]] = key_[i];
    key_.swap(key);
}

void find_neighbours(const std::vector<glm::vec3>& positions, const std::vector<float>& radii, float margin,
                     SpatialHash& hash, NeighbourLists& out) {
    float r_max = 0;
    for (float r : radii) r_max = std::max(r_max, r);
    hash.build(positions, std::max(2 * r_max + margin, 1e-6f));
    hash.pack(positions, radii);
    neighbour_lists(hash, positions, radii, margin, nullptr, out);
}

void neighbour_lists(const SpatialHash& hash, const std::vector<glm::vec3>& positions,
                     const std::vector<float>& radii, float margin, const uint8_t* query, NeighbourLists& out) {
    const size_t n = positions.size();

    // One pass over fixed chunks of grains, each into its own buffer, then
    // concatenated: the result does not depend on how chunks meet threads.
    constexpr size_t kChunk = 4096;
    const size_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<std::vector<uint32_t>> local(chunks);
    out.offset.assign(n + 1, 0);
    tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
        auto& buf = local[c];
        buf.clear();
        for (size_t i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) {
            if (query && !query[i]) {
                out.offset[i + 1] = uint32_t(buf.size());
                continue;
            }
            const glm::vec3 p = positions[i];
            const float ri = radii[i] + margin;
            hash.for_each_candidate_slot(p, [&](uint32_t s) {
                const glm::vec4 q = hash.packed(s);
                const glm::vec3 d = p - glm::vec3(q);
                const float reach = ri + q.w;
                if (glm::dot(d, d) < reach * reach) {
                    const uint32_t j = hash.grain(s);
                    if (j != i) buf.push_back(j);
                }
            });
            out.offset[i + 1] = uint32_t(buf.size());  // chunk-local end, fixed below
        }
    });
    std::vector<uint32_t> base(chunks + 1, 0);
    for (size_t c = 0; c < chunks; ++c) base[c + 1] = base[c] + uint32_t(local[c].size());
    out.list.resize(base[chunks]);
    tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
        std::copy(local[c].begin(), local[c].end(), out.list.begin() + base[c]);
        for (size_t i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) out.offset[i + 1] += base[c];
    });
}

}  // namespace snowfx::plugin::grains
