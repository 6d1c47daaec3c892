#include "render/sampler.h"

namespace snowfx::render {
namespace {

uint32_t reverse_bits(uint32_t x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
    return x;
}

// Laine-Karras style permutation with Burley's improved constants.
uint32_t lk_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// Owen scrambling of a 32-bit fixed-point value in [0, 1).
uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(lk_permutation(reverse_bits(x), seed));
}

// First two Sobol dimensions (a (0,2)-sequence in base 2).
uint32_t sobol0(uint32_t i) { return reverse_bits(i); }
// Second dimension: XOR of direction vectors v_k (v_0 = 2^31, v_k = v_{k-1} ^ v_{k-1} >> 1)
// for the set bits of i, via four byte-indexed tables.
struct Sobol1Tables {
    uint32_t t[4][256];
    Sobol1Tables() {
        uint32_t v[32];
        v[0] = 1u << 31;
        for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        for (int b = 0; b < 4; ++b)
            for (int x = 0; x < 256; ++x) {
                uint32_t r = 0;
                for (int k = 0; k < 8; ++k)
                    if (x & (1 << k)) r ^= v[8 * b + k];
                t[b][x] = r;
            }
    }
};
const Sobol1Tables kSobol1;

uint32_t sobol1(uint32_t i) {
    return kSobol1.t[0][i & 255] ^ kSobol1.t[1][(i >> 8) & 255] ^ kSobol1.t[2][(i >> 16) & 255] ^
           kSobol1.t[3][i >> 24];
}

float to_unit(uint32_t x) {
    // 24 bits: exactly representable, strictly below 1.
    return float(x >> 8) * 0x1p-24f;
}

}  // namespace

uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

Sampler::Sampler(uint32_t px, uint32_t py, uint32_t sample_index, uint64_t seed)
    : pixel_seed_(mix64(mix64(seed) ^ (uint64_t(px) << 32 | py))), index_(sample_index) {}

void Sampler::start_sample(uint32_t sample_index) {
    index_ = sample_index;
    dimension_ = 0;
}

float Sampler::get1d() {
    const uint64_t h = mix64(pixel_seed_ ^ (uint64_t(dimension_++) * 0x100000001b3ull));
    const uint32_t idx = nested_uniform_scramble(index_, uint32_t(h));
    return to_unit(nested_uniform_scramble(sobol0(idx), uint32_t(h >> 32)));
}

glm::vec2 Sampler::get2d() {
    const uint64_t h = mix64(pixel_seed_ ^ (uint64_t(dimension_) * 0x100000001b3ull));
    dimension_ += 2;
    const uint32_t idx = nested_uniform_scramble(index_, uint32_t(h));
    const uint64_t h2 = mix64(h);
    return {to_unit(nested_uniform_scramble(sobol0(idx), uint32_t(h >> 32))),
            to_unit(nested_uniform_scramble(sobol1(idx), uint32_t(h2)))};
}

}  // namespace snowfx::render
