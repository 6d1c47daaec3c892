// Counter-based random numbers for the accumulation simulation.
//
// Every random number is a pure function of (seed, particle id, step, slot),
// so results do not depend on the thread count or on the order in which
// particles are processed (no generator state is shared between threads).
#pragma once

#include "snowfx/common/constants.h"
#include "snowfx/common/rng.h"

#include <cmath>
#include <cstdint>

namespace snowfx::plugin::accumulation {

using common::mix64;

// A short random stream (SplitMix64) for one (seed, particle, step) key; the
// state starts one Weyl step past the key's hash (as it always has).
class StreamRng : public common::SplitMix64 {
public:
    StreamRng(uint64_t seed, uint64_t particle, uint64_t step)
        : SplitMix64(mix64(mix64(seed ^ 0xA0761D6478BD642Full) ^ mix64(particle) * 3 ^
                           mix64(step + 0x5851F42D4C957F2Dull)) +
                     common::kSplitMixGamma) {}
    // Standard normal via Box-Muller (one of the pair).
    float normal() {
        const float u1 = 1.0f - uniform();  // (0, 1]
        const float u2 = uniform();
        return std::sqrt(-2.0f * std::log(u1)) * std::cos(common::kTwoPiF * u2);
    }
};

}  // namespace snowfx::plugin::accumulation
