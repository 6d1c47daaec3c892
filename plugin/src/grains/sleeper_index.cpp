// Sleeping grains by cell (see sleeper_index.h).
#include "grains/sleeper_index.h"

#include <algorithm>

namespace snowfx::plugin::grains {

void SleeperIndex::reset(float cell) {
    cell_ = cell;
    inv_ = 1.0f / cell;
    count_ = 0;
    cells_.clear();
}

uint64_t SleeperIndex::key(const glm::ivec3& c) {
    auto b = [](int v) { return uint64_t(uint32_t(v + (1 << 20)) & 0x1fffffu); };
    return b(c.x) << 42 | b(c.y) << 21 | b(c.z);
}

uint64_t SleeperIndex::key(const glm::vec3& x) const { return key(cell_of(x)); }

void SleeperIndex::insert(uint32_t grain, const glm::vec3& x) {
    cells_[key(x)].push_back(grain);
    ++count_;
}

void SleeperIndex::erase(uint32_t grain, const glm::vec3& x) {
    auto it = cells_.find(key(x));
    if (it == cells_.end()) return;
    auto& v = it->second;
    auto g = std::find(v.begin(), v.end(), grain);
    if (g == v.end()) return;
    *g = v.back();
    v.pop_back();
    --count_;
    if (v.empty()) cells_.erase(it);
}

void SleeperIndex::gather(uint64_t k, std::vector<uint32_t>& out) const {
    auto it = cells_.find(k);
    if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
}

}  // namespace snowfx::plugin::grains
