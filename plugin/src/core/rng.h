// Counter-based random numbers: a value depends only on (seed, stream,
// index), never on which thread asks or in which order, so results are
// identical whatever the thread count.
#pragma once

#include "snowfx/common/hash.h"
#include "snowfx/common/rng.h"

#include <cstdint>

namespace snowfx::plugin::core {

// A small sequential generator (SplitMix64) seeded from (seed, stream, index):
// use one per element (sample, point, pixel...), not one per thread. The
// state starts one Weyl step past the key's hash (the generator's sequence
// since it was written; kept so generated geometry does not change).
class Rng : public common::SplitMix64 {
public:
    Rng(uint64_t seed, uint64_t stream, uint64_t index = 0)
        : SplitMix64(common::hash_combine(common::hash_combine(seed, stream), index) + common::kSplitMixGamma) {}
};

// Well-known stream ids so generators never share random sequences by accident.
enum Stream : uint64_t {
    kStreamOcclusion = 1,
    kStreamScatter = 2,
    kStreamNoise = 3,
    kStreamGrains = 4,
    kStreamFlakes = 5,
    kStreamSnowfall = 6,
    kStreamAccumulation = 7,
};

}  // namespace snowfx::plugin::core
