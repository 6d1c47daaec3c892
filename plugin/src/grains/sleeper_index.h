// The sleeping grains by coarse cell, kept up to date as grains fall asleep
// and wake, so that a substep finds the sleepers near its awake grains by
// looking up the awake grains' cells instead of testing every grain: a
// resting region costs nothing until something moving comes near.
//
// Cells are cubes of side `cell` on the global grid (keys: 21 bits per
// coordinate, wrapped: cells 2^21 apart share a key, which only adds far
// sleepers to a gather, never drops a near one). A cell's list is unordered;
// gather_around returns grain order.
//
// The cells sit in a flat open-addressing table (linear probing, keys
// mixed by common::mix64): a gather looks up 27 cells around every awake
// grain's cell each substep, and std::unordered_map's node chase and
// modulo made that a fifth of the 30k dragon settle's CPU. A cell that
// empties keeps its slot (reset() clears them all): gathering it adds
// nothing.
#pragma once

#include <glm/glm.hpp>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace snowfx::plugin::grains {

class SleeperIndex {
public:
    // Empties the index; cells of side `cell` (m, > 0).
    void reset(float cell);
    float cell() const { return cell_; }
    size_t size() const { return count_; }

    // The cell key of a point (and of the grid cell c).
    uint64_t key(const glm::vec3& x) const;
    static uint64_t key(const glm::ivec3& c);
    glm::ivec3 cell_of(const glm::vec3& x) const { return glm::ivec3(glm::floor(x * inv_)); }

    void insert(uint32_t grain, const glm::vec3& x);
    void erase(uint32_t grain, const glm::vec3& x);  // x: where it was inserted
    // Appends the sleepers of the cell with key k to out.
    void gather(uint64_t k, std::vector<uint32_t>& out) const;
    // The sleepers in the 27 cells around each of the cells `centres`
    // (keys), each once, in increasing grain order, into out. In parallel
    // (the first thread to reach a cell takes its sleepers; the sort makes
    // the result the same whatever the thread count).
    void gather_around(const std::vector<uint64_t>& centres, std::vector<uint32_t>& out) const;

private:
    static constexpr uint64_t kEmpty = ~uint64_t(0);  // no key has its top bit set
    // The cell of key k (its index in grains_), or -1.
    int64_t find(uint64_t k) const;
    // The cell of key k, made if new.
    uint32_t find_or_add(uint64_t k);
    void grow();

    float cell_ = 0, inv_ = 0;
    size_t count_ = 0;
    mutable uint32_t gathers_ = 0;
    std::vector<uint64_t> slot_key_;   // the table: a power of two of slots, kEmpty or a key
    std::vector<uint32_t> slot_cell_;  // its cell
    std::vector<std::vector<uint32_t>> grains_;          // per cell, its sleepers
    mutable std::unique_ptr<std::atomic<uint32_t>[]> taken_;  // per cell, the gather that last took it
    mutable size_t taken_size_ = 0;
};

}  // namespace snowfx::plugin::grains
