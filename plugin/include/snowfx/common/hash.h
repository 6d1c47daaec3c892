// Integer hashing: the SplitMix64 mixing function and the hashes built on it.
//
// Shared by the plugin and the renderer (header-only, no state, no dependency
// on either side) so that every seed, stream and lattice hash in the project is
// the same well-tested function, written once.
//
// SplitMix64: G. L. Steele, D. Lea, C. H. Flood, "Fast splittable pseudorandom
// number generators", OOPSLA 2014; the finaliser's shifts and multipliers are
// D. Stafford's "Mix13" variant, as in S. Vigna's reference splitmix64.c.
#pragma once

#include <cstdint>

namespace snowfx::common {

// The generator's increment: 2^64 / golden ratio, rounded to odd (a Weyl sequence
// with this step visits every 64-bit value once).
inline constexpr uint64_t kSplitMixGamma = 0x9e3779b97f4a7c15ull;
// The finaliser's two multipliers (Stafford's Mix13).
inline constexpr uint64_t kSplitMixMul1 = 0xbf58476d1ce4e5b9ull;
inline constexpr uint64_t kSplitMixMul2 = 0x94d049bb133111ebull;

// The SplitMix64 finaliser alone: a bijection of 64-bit integers in which every
// input bit flips about half the output bits.
constexpr uint64_t splitmix64_finalise(uint64_t z) {
    z = (z ^ (z >> 30)) * kSplitMixMul1;
    z = (z ^ (z >> 27)) * kSplitMixMul2;
    return z ^ (z >> 31);
}

// The project's 64-bit mixing hash, for seeds and keys: the output of one
// SplitMix64 step from state x (mix64(0) is splitmix64's first output from seed 0).
constexpr uint64_t mix64(uint64_t x) { return splitmix64_finalise(x + kSplitMixGamma); }

// A hash of two keys (order matters).
constexpr uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b)); }

// Mixes up to four integers into one seed, one mix64 per step.
constexpr uint64_t mix_seed(uint64_t a, uint64_t b = 0, uint64_t c = 0, uint64_t d = 0) {
    return mix64(mix64(mix64(mix64(a) ^ b) ^ c) ^ d);
}

// A 32-bit hash of an integer lattice cell (spatial hashing of grid cells):
// each coordinate times a large odd constant (xxHash64's primes and the golden
// ratio), then one multiply-xorshift round. Cheaper than mix64 per coordinate;
// good enough to spread neighbouring cells over a power-of-two table.
constexpr uint32_t hash_cell(int x, int y, int z) {
    uint64_t h = uint64_t(uint32_t(x)) * kSplitMixGamma ^ uint64_t(uint32_t(y)) * 0xc2b2ae3d27d4eb4full ^
                 uint64_t(uint32_t(z)) * 0x165667b19e3779f9ull;
    h ^= h >> 29;
    h *= kSplitMixMul1;
    return uint32_t(h ^ (h >> 32));
}

// Uniform floats from random bits: the top 24 (53) bits, so every value is
// exactly representable and the result lies in [0, 1).
constexpr float unit_float(uint64_t bits) { return float(bits >> 40) * 0x1.0p-24f; }
constexpr double unit_double(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

}  // namespace snowfx::common
