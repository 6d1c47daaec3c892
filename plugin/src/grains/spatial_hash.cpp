// Hashed grid build (counting sort) and neighbour lists.
#include "grains/spatial_hash.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace snowfx::grains {

void SpatialHash::build(const std::vector<glm::vec3>& positions, float cell_size) {
    cell_ = cell_size;
    inv_cell_ = 1.0f / cell_size;
    const size_t n = positions.size();
    uint32_t buckets = 1024;
    while (buckets < 2 * n) buckets <<= 1;
    mask_ = buckets - 1;

    std::vector<uint32_t> key(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            glm::ivec3 c = cell(positions[i]);
            key[i] = bucket(c.x, c.y, c.z);
        }
    });
    // Counting sort (sequential and stable: indices stay increasing per bucket).
    start_.assign(size_t(buckets) + 1, 0);
    for (size_t i = 0; i < n; ++i) ++start_[key[i] + 1];
    for (size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
    sorted_.resize(n);
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < n; ++i) sorted_[fill[key[i]]++] = uint32_t(i);
}

void find_neighbours(const std::vector<glm::vec3>& positions, const std::vector<float>& radii, float margin,
                     SpatialHash& hash, NeighbourLists& out) {
    const size_t n = positions.size();
    float r_max = 0;
    for (float r : radii) r_max = std::max(r_max, r);
    hash.build(positions, std::max(2 * r_max + margin, 1e-6f));

    auto visit = [&](size_t i, auto&& emit) {
        const glm::vec3 p = positions[i];
        const float ri = radii[i];
        hash.for_each_candidate(p, [&](uint32_t j) {
            if (j == i) return;
            glm::vec3 d = p - positions[j];
            float reach = ri + radii[j] + margin;
            if (glm::dot(d, d) < reach * reach) emit(j);
        });
    };
    out.offset.assign(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            uint32_t count = 0;
            visit(i, [&](uint32_t) { ++count; });
            out.offset[i + 1] = count;
        }
    });
    for (size_t i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
    out.list.resize(out.offset[n]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            uint32_t* dst = out.list.data() + out.offset[i];
            uint32_t* begin = dst;
            visit(i, [&](uint32_t j) { *dst++ = j; });
            std::sort(begin, dst);  // bucket order is not index order
        }
    });
}

}  // namespace snowfx::grains
