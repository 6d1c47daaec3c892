// Sleeping grains by cell (see sleeper_index.h).
#include "grains/sleeper_index.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>

namespace snowfx::plugin::grains {

namespace {
constexpr uint64_t kMask = 0x1fffffu;
constexpr int kBias = 1 << 20;
}  // namespace

void SleeperIndex::reset(float cell) {
    cell_ = cell;
    inv_ = 1.0f / cell;
    count_ = 0;
    cells_.clear();
}

uint64_t SleeperIndex::key(const glm::ivec3& c) {
    auto b = [](int v) { return uint64_t(uint32_t(v + kBias)) & kMask; };
    return b(c.x) << 42 | b(c.y) << 21 | b(c.z);
}

uint64_t SleeperIndex::key(const glm::vec3& x) const { return key(cell_of(x)); }

void SleeperIndex::insert(uint32_t grain, const glm::vec3& x) {
    cells_[key(x)].grains.push_back(grain);
    ++count_;
}

void SleeperIndex::erase(uint32_t grain, const glm::vec3& x) {
    auto it = cells_.find(key(x));
    if (it == cells_.end()) return;
    auto& v = it->second.grains;
    auto g = std::find(v.begin(), v.end(), grain);
    if (g == v.end()) return;
    *g = v.back();
    v.pop_back();
    --count_;
    if (v.empty()) cells_.erase(it);
}

void SleeperIndex::gather(uint64_t k, std::vector<uint32_t>& out) const {
    auto it = cells_.find(k);
    if (it != cells_.end()) out.insert(out.end(), it->second.grains.begin(), it->second.grains.end());
}

void SleeperIndex::gather_around(const std::vector<uint64_t>& centres, std::vector<uint32_t>& out) const {
    out.clear();
    if (count_ == 0 || centres.empty()) return;
    if (++gathers_ == 0) {  // the stamps wrapped: clear them
        for (auto& kv : cells_) kv.second.taken.store(0, std::memory_order_relaxed);
        gathers_ = 1;
    }
    const uint32_t stamp = gathers_;
    tbb::enumerable_thread_specific<std::vector<uint32_t>> found;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, centres.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<uint32_t>& mine = found.local();
        for (size_t c = r.begin(); c < r.end(); ++c) {
            const uint64_t k = centres[c];
            // Neighbours in the keys' own wrapped coordinates, so a step
            // across the wrap stays in its field.
            const int x = int((k >> 42) & kMask) - kBias, y = int((k >> 21) & kMask) - kBias,
                      z = int(k & kMask) - kBias;
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        auto it = cells_.find(key(glm::ivec3(x + dx, y + dy, z + dz)));
                        if (it == cells_.end()) continue;
                        if (it->second.taken.exchange(stamp, std::memory_order_relaxed) == stamp) continue;
                        mine.insert(mine.end(), it->second.grains.begin(), it->second.grains.end());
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
