// Counter-based random numbers: a value depends only on (seed, stream,
// index), never on which thread asks or in which order, so results are
// identical whatever the thread count.
#pragma once

#include <cstdint>

namespace snowfx::plugin::core {

// SplitMix64 finaliser: a strong 64-bit mixing function.
inline uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

inline uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b)); }

// A small sequential generator seeded from (seed, stream, index): use one per
// element (sample, point, pixel...), not one per thread.
class Rng {
public:
    Rng(uint64_t seed, uint64_t stream, uint64_t index = 0)
        : state_(hash_combine(hash_combine(seed, stream), index)) {}
    uint64_t next_u64() { return mix64(state_ += 0x9e3779b97f4a7c15ull); }
    // Uniform in [0, 1) with 24 random bits (exactly representable floats).
    float uniform() { return static_cast<float>(next_u64() >> 40) * 0x1.0p-24f; }
    double uniform_double() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
    // Uniform integer in [0, n).
    uint32_t below(uint32_t n) { return static_cast<uint32_t>((next_u64() >> 32) * n >> 32); }
private:
    uint64_t state_;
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
