// Neighbour search for grains: a uniform grid with sorted cell lists
// (Green, "Particle simulation using CUDA"; Macklin et al. 2014, section 4).
//
// Grains are counting-sorted by cell key, so each cell's grains are
// contiguous and in increasing index order. The key is the cell's linear
// index in the grains' bounding box of cells when that box is small (at most
// a few cells per grain: the usual case), so a query reads nine contiguous
// runs of three cells; a sparse scene (grains scattered far apart, or a thin
// shell over a large object) falls back to a well-mixed hash of the cell
// coordinates. Everything is a pure function
// of the positions, so the neighbour lists, and the solver using them, do not
// depend on the thread count.
#pragma once

#include "snowfx/common/hash.h"

#include <glm/glm.hpp>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

class SpatialHash {
public:
    // cell_size >= the largest query distance.
    void build(const std::vector<glm::vec3>& positions, float cell_size);

    // Calls f(j) for every grain j whose cell is within one cell of p's
    // (a superset of the grains within cell_size of p), each once, in a
    // fixed order.
    template <class F>
    void for_each_candidate(const glm::vec3& p, F&& f) const;

    // Same visit as for_each_candidate, but f(slot) gets the candidate's
    // slot in cell order: grain(slot) is its index and, after pack(),
    // packed(slot) its position and radius, stored contiguously per cell so
    // the candidates of a query are read in runs instead of all over memory.
    template <class F>
    void for_each_candidate_slot(const glm::vec3& p, F&& f) const;
    uint32_t grain(uint32_t slot) const { return sorted_[slot]; }
    void pack(const std::vector<glm::vec3>& positions, const std::vector<float>& radii);
    const glm::vec4& packed(uint32_t slot) const { return packed_[slot]; }

    float cell_size() const { return cell_; }
    bool dense() const { return dense_; }

    // The grid cell of a point, and the grains grouped by key: the slots
    // key_begin(k) .. key_begin(k + 1) hold key k's grains, each cell's in
    // increasing index (dense: a key is one cell; sparse: a bucket of cells).
    // For the Gauss–Seidel colour schedule (colour_schedule.h).
    glm::ivec3 cell_of(const glm::vec3& p) const { return cell(p); }
    size_t keys() const { return start_.empty() ? 0 : start_.size() - 1; }
    uint32_t key_begin(size_t k) const { return start_[k]; }

    // The grains in spatial order, each cell's grains in increasing index:
    // dense, the cells in row order (the keys'); sparse, along a Morton
    // curve (the buckets are in random order). Grains stored in this order
    // find their neighbours (and a sweep its grains) close by in memory.
    std::vector<uint32_t> spatial_order() const;
    // After the grains were renumbered (grain `order[k]` is now grain k, as
    // the caller did to its own arrays with spatial_order()): the hash
    // indexes the new numbers. Each cell's grains stay in increasing index,
    // so neighbour lists and colour runs hold the same grains in the same
    // order of cells; packed() is unchanged.
    void renumber(const std::vector<uint32_t>& order);

private:
    glm::ivec3 cell(const glm::vec3& p) const { return glm::ivec3(glm::floor(p * inv_cell_)); }
    uint32_t bucket(int x, int y, int z) const { return common::hash_cell(x, y, z) & mask_; }

    float cell_ = 1, inv_cell_ = 1;
    bool dense_ = true;
    glm::ivec3 lo_{0}, dim_{0};     // dense: the box of cells
    uint32_t mask_ = 0;             // hashed: buckets - 1
    std::vector<uint32_t> key_;     // per grain
    std::vector<uint32_t> start_;   // key -> first slot in sorted_, size keys + 1
    std::vector<uint32_t> sorted_;  // grain indices grouped by key
    std::vector<glm::vec4> packed_; // (position, radius) per slot, after pack()
    std::vector<glm::ivec3> slot_cell_;  // hashed: each slot's cell
};

// Compressed neighbour lists: for grain i, neighbours are
// list[offset[i] .. offset[i + 1]), in a fixed (position-determined) order.
struct NeighbourLists {
    std::vector<uint32_t> offset;
    std::vector<uint32_t> list;
};

// Pairs (i, j), i != j, with |p_i - p_j| < r_i + r_j + margin. Parallel and
// deterministic.
void find_neighbours(const std::vector<glm::vec3>& positions, const std::vector<float>& radii, float margin,
                     SpatialHash& hash, NeighbourLists& out);

// The lists of the grains with query[i] != 0 only (the others get empty
// lists), against every grain in `hash`, which must have been built and
// packed from the same positions and radii with a cell of at least
// 2 r_max + margin. query == nullptr: every grain.
void neighbour_lists(const SpatialHash& hash, const std::vector<glm::vec3>& positions,
                     const std::vector<float>& radii, float margin, const uint8_t* query, NeighbourLists& out);

template <class F>
void SpatialHash::for_each_candidate(const glm::vec3& p, F&& f) const {
    for_each_candidate_slot(p, [&](uint32_t s) { f(sorted_[s]); });
}

template <class F>
void SpatialHash::for_each_candidate_slot(const glm::vec3& p, F&& f) const {
    const glm::ivec3 c = cell(p);
    if (dense_) {
        const glm::ivec3 q = c - lo_;
        const int x0 = std::max(q.x - 1, 0), x1 = std::min(q.x + 1, dim_.x - 1);
        if (x0 > x1) return;
        for (int z = std::max(q.z - 1, 0); z <= std::min(q.z + 1, dim_.z - 1); ++z)
            for (int y = std::max(q.y - 1, 0); y <= std::min(q.y + 1, dim_.y - 1); ++y) {
                const uint32_t row = (uint32_t(z) * uint32_t(dim_.y) + uint32_t(y)) * uint32_t(dim_.x);
                for (uint32_t s = start_[row + uint32_t(x0)], e = start_[row + uint32_t(x1) + 1]; s < e; ++s) f(s);
            }
        return;
    }
    // Hashed: the 27 cells' buckets, keeping only the grains of the cell
    // itself (a bucket may hold other cells too): each grain is visited once,
    // in cell order, with no sorting or deduplication per query.
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const glm::ivec3 q(c.x + dx, c.y + dy, c.z + dz);
                const uint32_t b = bucket(q.x, q.y, q.z);
                for (uint32_t s = start_[b], e = start_[b + 1]; s < e; ++s)
                    if (slot_cell_[s] == q) f(s);
            }
}

}  // namespace snowfx::plugin::grains
