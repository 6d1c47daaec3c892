// Neighbour search for grains: a hashed uniform grid with sorted cell lists
// (Green, "Particle simulation using CUDA"; Macklin et al. 2014, section 4).
//
// Grains are counting-sorted by the hash of their cell, so each bucket's
// grains are contiguous and in increasing index order; a query visits the
// distinct buckets of the 27 cells around a point in increasing bucket
// order. Everything is a pure function of the positions, so the neighbour
// lists, and the solver using them, do not depend on the thread count.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::grains {

class SpatialHash {
public:
    // cell_size >= the largest query distance.
    void build(const std::vector<glm::vec3>& positions, float cell_size);

    // Calls f(j) for every grain j whose cell is within one cell of p's
    // (a superset of the grains within cell_size of p), each once, in a
    // fixed order.
    template <class F>
    void for_each_candidate(const glm::vec3& p, F&& f) const;

    float cell_size() const { return cell_; }

private:
    uint32_t bucket(int x, int y, int z) const {
        uint32_t h = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u ^ uint32_t(z) * 83492791u;
        return h & mask_;
    }
    glm::ivec3 cell(const glm::vec3& p) const { return glm::ivec3(glm::floor(p * inv_cell_)); }

    float cell_ = 1, inv_cell_ = 1;
    uint32_t mask_ = 0;
    std::vector<uint32_t> start_;   // bucket -> first slot in sorted_, size buckets + 1
    std::vector<uint32_t> sorted_;  // grain indices grouped by bucket
};

// Compressed neighbour lists: for grain i, neighbours are
// list[offset[i] .. offset[i + 1]), in increasing index order.
struct NeighbourLists {
    std::vector<uint32_t> offset;
    std::vector<uint32_t> list;
};

// Pairs (i, j), i != j, with |p_i - p_j| < r_i + r_j + margin. Parallel and
// deterministic.
void find_neighbours(const std::vector<glm::vec3>& positions, const std::vector<float>& radii, float margin,
                     SpatialHash& hash, NeighbourLists& out);

template <class F>
void SpatialHash::for_each_candidate(const glm::vec3& p, F&& f) const {
    glm::ivec3 c = cell(p);
    uint32_t buckets[27];
    int n = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) buckets[n++] = bucket(c.x + dx, c.y + dy, c.z + dz);
    // Two cells may share a bucket: visit each bucket once, in sorted order.
    for (int i = 1; i < 27; ++i)
        for (int k = i; k > 0 && buckets[k - 1] > buckets[k]; --k) std::swap(buckets[k - 1], buckets[k]);
    for (int i = 0; i < 27; ++i) {
        if (i > 0 && buckets[i] == buckets[i - 1]) continue;
        for (uint32_t s = start_[buckets[i]], e = start_[buckets[i] + 1]; s < e; ++s) f(sorted_[s]);
    }
}

}  // namespace snowfx::grains
