// Sleeping grains by cell (see sleeper_index.h).
#include "grains/sleeper_index.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "snowfx/common/hash.h"

#include <algorithm>

namespace snowfx::plugin::grains {

namespace {
constexpr uint64_t kMask = 0x1fffffu;
constexpr int kBias = 1 << 20;
// A key's cell, in the keys' own wrapped coordinates (key()'s inverse there).
glm::ivec3 cell_of_key(uint64_t k) {
    return {int((k >> 42) & kMask) - kBias, int((k >> 21) & kMask) - kBias, int(k & kMask) - kBias};
}
}  // namespace

void SleeperIndex::reset(float cell) {
    cell_ = cell;
    inv_ = 1.0f / cell;
    count_ = 0;
    slot_key_.assign(1024, kEmpty);
    slot_cell_.assign(1024, 0);
    grains_.clear();
    taken_.reset();
    taken_size_ = 0;
    gathers_ = 0;
}

int64_t SleeperIndex::find(uint64_t k) const {
    if (slot_key_.empty()) return -1;
    const size_t mask = slot_key_.size() - 1;
    for (size_t s = common::mix64(k) & mask;; s = (s + 1) & mask) {
        if (slot_key_[s] == k) return slot_cell_[s];
        if (slot_key_[s] == kEmpty) return -1;
    }
}

void SleeperIndex::grow() {
    std::vector<uint64_t> keys(std::max<size_t>(1024, 2 * slot_key_.size()), kEmpty);
    std::vector<uint32_t> cells(keys.size(), 0);
    const size_t mask = keys.size() - 1;
    for (size_t o = 0; o < slot_key_.size(); ++o) {
        if (slot_key_[o] == kEmpty) continue;
        size_t s = common::mix64(slot_key_[o]) & mask;
        while (keys[s] != kEmpty) s = (s + 1) & mask;
        keys[s] = slot_key_[o], cells[s] = slot_cell_[o];
    }
    slot_key_.swap(keys), slot_cell_.swap(cells);
}

uint32_t SleeperIndex::find_or_add(uint64_t k) {
    if (2 * (grains_.size() + 1) > slot_key_.size()) grow();  // load at most one half
    const size_t mask = slot_key_.size() - 1;
    size_t s = common::mix64(k) & mask;
    for (; slot_key_[s] != kEmpty; s = (s + 1) & mask)
        if (slot_key_[s] == k) return slot_cell_[s];
    slot_key_[s] = k, slot_cell_[s] = uint32_t(grains_.size());
    grains_.emplace_back();
    return slot_cell_[s];
}

uint64_t SleeperIndex::key(const glm::ivec3& c) {
    auto b = [](int v) { return uint64_t(uint32_t(v + kBias)) & kMask; };
    return b(c.x) << 42 | b(c.y) << 21 | b(c.z);
}

uint64_t SleeperIndex::key(const glm::vec3& x) const { return key(cell_of(x)); }

void SleeperIndex::insert(uint32_t grain, const glm::vec3& x) {
    grains_[find_or_add(key(x))].push_back(grain);
    ++count_;
}

void SleeperIndex::erase(uint32_t grain, const glm::vec3& x) {
    const int64_t c = find(key(x));
    if (c < 0) return;
    auto& v = grains_[size_t(c)];
    auto g = std::find(v.begin(), v.end(), grain);
    if (g == v.end()) return;
    *g = v.back();
    v.pop_back();
    --count_;
}

void SleeperIndex::gather(uint64_t k, std::vector<uint32_t>& out) const {
    const int64_t c = find(k);
    if (c >= 0) out.insert(out.end(), grains_[size_t(c)].begin(), grains_[size_t(c)].end());
}

void SleeperIndex::gather_around(const std::vector<uint64_t>& centres, std::vector<uint32_t>& out) const {
    out.clear();
    if (count_ == 0 || centres.empty()) return;
    if (taken_size_ < grains_.size()) {  // cells were added: new stamps (all clear)
        taken_size_ = grains_.capacity();
        taken_.reset(new std::atomic<uint32_t>[taken_size_]);
        for (size_t c = 0; c < taken_size_; ++c) taken_[c].store(0, std::memory_order_relaxed);
        gathers_ = 0;
    }
    if (++gathers_ == 0) {  // the stamps wrapped: clear them
        for (size_t c = 0; c < taken_size_; ++c) taken_[c].store(0, std::memory_order_relaxed);
        gathers_ = 1;
    }
    const uint32_t stamp = gathers_;
    tbb::enumerable_thread_specific<std::vector<uint32_t>> found;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, centres.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<uint32_t>& mine = found.local();
        uint64_t last = kEmpty;
        for (size_t c = r.begin(); c < r.end(); ++c) {
            const uint64_t k = centres[c];
            // Neighbours in the keys' own wrapped coordinates, so a step
            // across the wrap stays in its field.
            const glm::ivec3 at = cell_of_key(k);
            const int x = at.x, y = at.y, z = at.z;
            // The centres are sorted: after the cell just below along z
            // (same x, y) only the layer dz = +1 is new to this task; the
            // rest it looked up already (taken, empty or absent: the index
            // does not change during a gather), so the set is the same.
            const bool follows = last != kEmpty && k == key(cell_of_key(last) + glm::ivec3(0, 0, 1));
            last = k;
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = follows ? 1 : -1; dz <= 1; ++dz) {
                        const int64_t cell = find(key(glm::ivec3(x + dx, y + dy, z + dz)));
                        if (cell < 0) continue;
                        const std::vector<uint32_t>& g = grains_[size_t(cell)];
                        if (g.empty()) continue;
                        std::atomic<uint32_t>& t = taken_[size_t(cell)];
                        if (t.load(std::memory_order_relaxed) == stamp ||
                            t.exchange(stamp, std::memory_order_relaxed) == stamp)
                            continue;
                        mine.insert(mine.end(), g.begin(), g.end());
                    }
        }
    });
    size_t total = 0;
    for (const auto& v : found) total += v.size();
    out.reserve(total);
    for (const auto& v : found) out.insert(out.end(), v.begin(), v.end());
    tbb::parallel_sort(out.begin(), out.end());
}

}  // namespace snowfx::plugin::grains
