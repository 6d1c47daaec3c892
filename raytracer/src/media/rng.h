// A small deterministic random number generator for random walks (PCG32,
// O'Neill 2014). A walk draws thousands of numbers, so it owns one stream,
// seeded by the caller from (pixel, sample, depth) — never per thread —
// which keeps renders bit-identical whatever the thread count.
#pragma once

#include "snowfx/common/hash.h"

#include <cstdint>

namespace snowfx::media {

class Rng {
public:
    explicit Rng(uint64_t seed = 0, uint64_t stream = 0) { reseed(seed, stream); }

    void reseed(uint64_t seed, uint64_t stream = 0) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;
        next_u32();
        state_ += seed;
        next_u32();
    }

    uint32_t next_u32() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    // Uniform in [0, 1), 53 bits.
    double uniform() {
        uint64_t hi = next_u32(), lo = next_u32();
        return double(((hi << 32) | lo) >> 11) * 0x1.0p-53;
    }

private:
    uint64_t state_ = 0, inc_ = 1;
};

// Mixes several integers into one seed (snowfx/common/hash.h).
using common::mix_seed;

}  // namespace snowfx::media
