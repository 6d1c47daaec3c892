#include "media/walk_counters.h"

#include <cmath>

namespace snowfx::media {

namespace {
uint64_t fixed(double v, double scale) { return v > 0.0 ? uint64_t(std::llround(v * scale)) : 0; }
}  // namespace

void WalkCounters::add(const WalkResult& r) {
    constexpr auto relaxed = std::memory_order_relaxed;
    walks_.fetch_add(1, relaxed);
    exited_.fetch_add(r.exited ? 1 : 0, relaxed);
    capped_.fetch_add(r.capped ? 1 : 0, relaxed);
    bounces_.fetch_add(uint64_t(r.bounces), relaxed);
    contacts_.fetch_add(uint64_t(r.contacts), relaxed);
    length_um_.fetch_add(fixed(r.length, 1e6), relaxed);
    for (int c = 0; c < 3; ++c) {
        exit_weight_[c].fetch_add(fixed(r.weight[c], kScale), relaxed);
        capped_weight_[c].fetch_add(fixed(r.capped_weight[c], kScale), relaxed);
    }
}

void WalkCounters::reset() {
    walks_ = 0; exited_ = 0; capped_ = 0; bounces_ = 0; contacts_ = 0; length_um_ = 0; split_exits_ = 0;
    for (int c = 0; c < 3; ++c) { exit_weight_[c] = 0; capped_weight_[c] = 0; }
}

WalkStats WalkCounters::snapshot() const {
    WalkStats s;
    s.walks = walks_.load(); s.exited = exited_.load(); s.capped = capped_.load(); s.bounces = bounces_.load();
    s.contacts = contacts_.load();
    s.length = double(length_um_.load()) * 1e-6;
    for (int c = 0; c < 3; ++c) {
        s.exit_weight[c] = double(exit_weight_[c].load()) / kScale;
        s.capped_weight[c] = double(capped_weight_[c].load()) / kScale;
    }
    return s;
}

WalkCounters& global_walk_counters() {
    static WalkCounters counters;
    return counters;
}

}  // namespace snowfx::media
