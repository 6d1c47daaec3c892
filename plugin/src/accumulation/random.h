// Counter-based random numbers for the accumulation simulation.
//
// Every random number is a pure function of (seed, particle id, step, slot),
// so results do not depend on the thread count or on the order in which
// particles are processed (no generator state is shared between threads).
#pragma once

#include <cmath>
#include <cstdint>

namespace snowfx::plugin::accumulation {

// SplitMix64 finaliser: a fast, well-mixed 64-bit bijection.
inline uint64_t mix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A short random stream for one (seed, particle, step) key.
class StreamRng {
public:
    StreamRng(uint64_t seed, uint64_t particle, uint64_t step)
        : state_(mix64(mix64(seed ^ 0xA0761D6478BD642Full) ^ mix64(particle) * 3 ^ mix64(step + 0x5851F42D4C957F2Dull))) {}
    uint64_t next_u64() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }
    // Uniform in [0, 1), 24 bits (exact as a float).
    float uniform() { return float(next_u64() >> 40) * (1.0f / 16777216.0f); }
    // Standard normal via Box-Muller (one of the pair).
    float normal() {
        const float u1 = 1.0f - uniform();  // (0, 1]
        const float u2 = uniform();
        return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
    }
private:
    uint64_t state_;
};

}  // namespace snowfx::plugin::accumulation
