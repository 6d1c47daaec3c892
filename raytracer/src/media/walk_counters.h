// Process-wide counters of the random walks a renderer ran (walks, bounces,
// walks stopped at the cap and the weight they still carried), for the
// benchmark and for render statistics. Sums are kept in fixed point so that
// the totals do not depend on the order threads add them in.
#pragma once

#include "media/random_walk.h"

#include <atomic>
#include <cstdint>

namespace snowfx::media {

class WalkCounters {
public:
    void add(const WalkResult& r);
    void reset();
    WalkStats snapshot() const;  // exit_weight / capped_weight rounded to 2^-20 per walk
    // Exits whose sky was split (material_snow.cpp, exit_rays).
    void add_split_exit() { split_exits_.fetch_add(1, std::memory_order_relaxed); }
    uint64_t split_exits() const { return split_exits_.load(); }

private:
    static constexpr double kScale = 1048576.0;  // 2^20
    std::atomic<uint64_t> walks_{0}, exited_{0}, capped_{0}, bounces_{0}, contacts_{0};
    std::atomic<uint64_t> length_um_{0}, split_exits_{0};
    std::atomic<uint64_t> exit_weight_[3] = {0, 0, 0}, capped_weight_[3] = {0, 0, 0};
};

// The counters every snow material adds to.
WalkCounters& global_walk_counters();

}  // namespace snowfx::media
