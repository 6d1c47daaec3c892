// Grid build (counting sort over cell keys) and neighbour lists.
#include "grains/spatial_hash.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace snowfx::grains {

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

}  // namespace snowfx::grains
