// Per-pixel low-discrepancy sampler: Owen-scrambled Sobol (0,2) pairs with
// per-dimension index shuffling (Burley 2020, "Practical Hash-based Owen
// Scrambling"). Every value depends only on (pixel, sample index, dimension,
// seed), never on the thread or the order of tiles: images are bit-identical
// for any thread count. Dimensions are consumed in order by get1d/get2d; any
// number of dimensions is available (long random walks included).
//
// Speed: called several times per bounce, so the draws are inline and use
// the identity scramble(x) = reverse(lk(reverse(x))) to cancel the bit
// reversals that meet: reverse(sobol0(i)) = i, and the second dimension's
// direction vectors are tabulated already reversed. The sample index is
// reversed once per sample. The values are those of the plain formulation
// (reverse_bits / nested_uniform_scramble / sobol0 / sobol1 below).
#pragma once

#include "snowfx/common/hash.h"

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::render {

// 64-bit mixing hash (splitmix64 finaliser), for seeds (snowfx/common/hash.h).
using common::mix64;

namespace sobol {

constexpr uint32_t reverse_bits(uint32_t x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x >> 8) & 0x00ff00ffu);  // with the line above: a byte swap
    x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
    x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
    x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
    return x;
}

// Laine-Karras style permutation with Burley's improved constants (acts on
// bit-reversed values: carries run towards the less significant output bits).
inline uint32_t lk_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// Owen scrambling of a 32-bit fixed-point value in [0, 1).
inline uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(lk_permutation(reverse_bits(x), seed));
}

// The first two Sobol dimensions (a (0,2)-sequence in base 2): sobol0(i) is
// the radical inverse; sobol1 XORs the direction vectors
// v_0 = 2^31, v_k = v_{k-1} ^ v_{k-1} >> 1 of the set bits of i.
inline uint32_t sobol0(uint32_t i) { return reverse_bits(i); }
uint32_t sobol1(uint32_t i);

// The third Sobol dimension (primitive polynomial x² + x + 1, m = 1, 3):
// with sobol0 and sobol1 a (1, 3)-sequence, so every 2^m consecutive points
// form a (1, m, 3)-net.
uint32_t sobol2(uint32_t i);

// reverse_bits(sobol1(i)), from byte-indexed tables of reversed direction vectors.
struct Sobol1ReversedTables { uint32_t t[4][256]; };
extern const Sobol1ReversedTables kSobol1Reversed;
inline uint32_t sobol1_reversed(uint32_t i) {
    const auto& t = kSobol1Reversed.t;
    return t[0][i & 255] ^ t[1][(i >> 8) & 255] ^ t[2][(i >> 16) & 255] ^ t[3][i >> 24];
}

// 24 bits: exactly representable, strictly below 1.
inline float to_unit(uint32_t x) { return float(x >> 8) * 0x1p-24f; }

}  // namespace sobol

// Replicas (randomised QMC): with `replicas` = K > 1 a pixel's samples are K
// independently scrambled copies of the sequence, interleaved: sample s is
// point s / K of replica s mod K. The replicas' means are independent and
// identically distributed, so their spread estimates the error of the pixel
// mean honestly (the spread of one scrambled sequence's samples overstates
// it: its points are stratified). Replica 0 is the plain sequence (K = 1).
class Sampler {
public:
    Sampler(uint32_t px, uint32_t py, uint32_t sample_index, uint64_t seed, uint32_t replicas = 1)
        : base_seed_(mix64(mix64(seed) ^ (uint64_t(px) << 32 | py))), pixel_seed_(base_seed_),
          replicas_(replicas ? replicas : 1) {
        start_sample(sample_index);
    }
    // Restart at dimension 0 for another sample of the same pixel.
    void start_sample(uint32_t sample_index) {
        const uint32_t replica = sample_index % replicas_;
        pixel_seed_ = replica ? mix64(base_seed_ ^ (uint64_t(replica) * 0xd1b54a32d192ed03ull)) : base_seed_;
        index_reversed_ = sobol::reverse_bits(sample_index / replicas_);
        dimension_ = 0;
    }
    // The replica sample `sample_index` belongs to.
    uint32_t replica_of(uint32_t sample_index) const { return sample_index % replicas_; }

    // nested_uniform_scramble(sobol0(shuffled index), h_hi) with
    // shuffled index = nested_uniform_scramble(index, h_lo).
    float get1d() {
        using namespace sobol;
        const uint64_t h = dimension_hash(dimension_++);
        const uint32_t idx = reverse_bits(lk_permutation(index_reversed_, uint32_t(h)));
        return to_unit(reverse_bits(lk_permutation(idx, uint32_t(h >> 32))));
    }
    glm::vec2 get2d() {
        using namespace sobol;
        const uint64_t h = dimension_hash(dimension_);
        dimension_ += 2;
        const uint32_t idx = reverse_bits(lk_permutation(index_reversed_, uint32_t(h)));
        const uint32_t h2 = uint32_t(mix64(h));
        return {to_unit(reverse_bits(lk_permutation(idx, uint32_t(h >> 32)))),
                to_unit(reverse_bits(lk_permutation(sobol1_reversed(idx), h2)))};
    }
    // The third coordinate of the 3D point whose first two are the get2d()
    // drawn at `pair_dimension` (the same shuffled index, scrambled with its
    // own seed): a pixel's samples are then stratified jointly in (x, y, this),
    // e.g. film position and shutter time, so a small moving object's coverage
    // of a pixel converges faster than with a padded, independent dimension.
    // Draws no dimension.
    float get_third(uint32_t pair_dimension) const {
        using namespace sobol;
        const uint64_t h = dimension_hash(pair_dimension);
        const uint32_t idx = reverse_bits(lk_permutation(index_reversed_, uint32_t(h)));
        return to_unit(nested_uniform_scramble(sobol2(idx), uint32_t(mix64(h ^ 0x7468697264ull))));  // "third"
    }
    // Consumes n dimensions whose values the caller does not need (a pinhole
    // camera's lens sample): later dimensions keep their values, unpaid for.
    void skip(uint32_t n) { dimension_ += n; }
    uint32_t dimension() const { return dimension_; }

private:
    friend struct SamplerBatchAccess;  // sampler_batch.cpp: the same draws, vectorised
    uint64_t dimension_hash(uint32_t d) const { return mix64(pixel_seed_ ^ (uint64_t(d) * 0x100000001b3ull)); }

    uint64_t base_seed_;
    uint64_t pixel_seed_;  // base_seed_ for replica 0, a hash of it for the others
    uint32_t replicas_ = 1;
    uint32_t index_reversed_ = 0;
    uint32_t dimension_ = 0;
};

}  // namespace snowfx::render
