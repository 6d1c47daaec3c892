// SplitMix64, the project's small sequential random number generator.
//
// Shared by the plugin and the renderer (header-only, no dependency on either
// side). Determinism rule: a generator is seeded from what it draws for (seed,
// element, stream), one per element, never one per thread, so results do not
// depend on the thread count. Satisfies UniformRandomBitGenerator, so it also
// drives <random> distributions (whose outputs are not portable across
// standard libraries: project code uses the members below).
#pragma once

#include "snowfx/common/hash.h"

#include <cstdint>

namespace snowfx::common {

class SplitMix64 {
public:
    using result_type = uint64_t;
    constexpr explicit SplitMix64(uint64_t state = 0) : state_(state) {}

    // Steele et al.'s next(): advance the Weyl state, return its finalised value.
    constexpr uint64_t next_u64() { return splitmix64_finalise(state_ += kSplitMixGamma); }
    constexpr uint64_t operator()() { return next_u64(); }
    static constexpr uint64_t min() { return 0; }
    static constexpr uint64_t max() { return ~uint64_t(0); }

    // Uniform in [0, 1) with 24 random bits (exactly representable floats).
    constexpr float uniform() { return unit_float(next_u64()); }
    // Uniform in [0, 1) with 53 random bits.
    constexpr double uniform_double() { return unit_double(next_u64()); }
    // Uniform integer in [0, n) (Lemire's multiply-shift on the top 32 bits).
    constexpr uint32_t below(uint32_t n) { return uint32_t((next_u64() >> 32) * n >> 32); }

    constexpr uint64_t state() const { return state_; }

private:
    uint64_t state_;
};

}  // namespace snowfx::common
