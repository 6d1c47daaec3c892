#include "render/perf/sampler_batch.h"

#include "snowfx/common/hash.h"

// GCC 12's AVX-512 headers trip -Wuninitialized on their own undefined
// registers (_mm512_undefined_*) when inlined: a known false positive.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include <atomic>

namespace snowfx::render {

struct SamplerBatchAccess {
    static uint64_t pixel_seed(const Sampler& s) { return s.pixel_seed_; }
    static uint32_t index_reversed(const Sampler& s) { return s.index_reversed_; }
    static uint32_t& dimension(Sampler& s) { return s.dimension_; }
};

namespace {

std::atomic<bool> g_force_scalar{false};

bool cpu_has_vector_draws() {
    static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
                           __builtin_cpu_supports("gfni");
    return ok;
}

#define SNOWFX_DRAW_TARGET __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw,gfni,avx2")))

// common::mix64 (snowfx/common/hash.h) of eight 64-bit lanes.
SNOWFX_DRAW_TARGET inline __m512i mix64_x8(__m512i x) {
    using namespace common;
    x = _mm512_add_epi64(x, _mm512_set1_epi64(int64_t(kSplitMixGamma)));
    x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 30)), _mm512_set1_epi64(int64_t(kSplitMixMul1)));
    x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 27)), _mm512_set1_epi64(int64_t(kSplitMixMul2)));
    return _mm512_xor_si512(x, _mm512_srli_epi64(x, 31));
}

// sobol::lk_permutation of eight 32-bit lanes.
SNOWFX_DRAW_TARGET inline __m256i lk_x8(__m256i x, __m256i seed) {
    x = _mm256_add_epi32(x, seed);
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0x6c50b47cu))));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0xb82f1e52u))));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0xc7afe638u))));
    x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0x8d22f6e6u))));
    return x;
}

// sobol::reverse_bits: the bytes of each lane swapped, then the bits of
// each byte reversed by the GF(2) affine map whose matrix is the anti-diagonal.
SNOWFX_DRAW_TARGET inline __m256i reverse_x8(__m256i x) {
    const __m256i swap = _mm256_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12,  //
                                          3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
    x = _mm256_shuffle_epi8(x, swap);
    return _mm256_gf2p8affine_epi64_epi8(x, _mm256_set1_epi64x(int64_t(0x8040201008040201ull)), 0);
}

// sobol::to_unit: exact (24-bit integers convert exactly).
SNOWFX_DRAW_TARGET inline __m256 to_unit_x8(__m256i x) {
    return _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(x, 8)), _mm256_set1_ps(0x1p-24f));
}

SNOWFX_DRAW_TARGET inline __m256i low32(__m512i x) { return _mm512_cvtepi64_epi32(x); }
SNOWFX_DRAW_TARGET inline __m256i high32(__m512i x) { return _mm512_cvtepi64_epi32(_mm512_srli_epi64(x, 32)); }

// Sampler::dimension_hash of dimensions d (eight lanes) for pixel seeds `seed`.
SNOWFX_DRAW_TARGET inline __m512i dimension_hash_x8(__m512i seed, __m256i d) {
    const __m512i dk = _mm512_mullo_epi64(_mm512_cvtepu32_epi64(d), _mm512_set1_epi64(int64_t(0x100000001b3ull)));
    return mix64_x8(_mm512_xor_si512(seed, dk));
}

// sobol::sobol1_reversed: four table lookups per lane.
SNOWFX_DRAW_TARGET inline __m256i sobol1_reversed_x8(__m256i i) {
    const auto& t = sobol::kSobol1Reversed.t;
    const __m256i byte = _mm256_set1_epi32(255);
    __m256i r = _mm256_i32gather_epi32(reinterpret_cast<const int*>(t[0]), _mm256_and_si256(i, byte), 4);
    r = _mm256_xor_si256(r, _mm256_i32gather_epi32(reinterpret_cast<const int*>(t[1]),
                                                   _mm256_and_si256(_mm256_srli_epi32(i, 8), byte), 4));
    r = _mm256_xor_si256(r, _mm256_i32gather_epi32(reinterpret_cast<const int*>(t[2]),
                                                   _mm256_and_si256(_mm256_srli_epi32(i, 16), byte), 4));
    r = _mm256_xor_si256(r, _mm256_i32gather_epi32(reinterpret_cast<const int*>(t[3]), _mm256_srli_epi32(i, 24), 4));
    return r;
}

// The state of eight samplers, each advanced by `consumed` dimensions.
struct Lanes8 {
    __m512i seed;
    __m256i index, dim;
};

SNOWFX_DRAW_TARGET inline Lanes8 load_lanes_x8(Sampler* const* s, uint32_t consumed) {
    alignas(64) uint64_t seeds[8];
    alignas(32) uint32_t ir[8], dim[8];
    for (int k = 0; k < 8; ++k) {
        seeds[k] = SamplerBatchAccess::pixel_seed(*s[k]);
        ir[k] = SamplerBatchAccess::index_reversed(*s[k]);
        uint32_t& d = SamplerBatchAccess::dimension(*s[k]);
        dim[k] = d;
        d += consumed;
    }
    return {_mm512_load_si512(seeds), _mm256_load_si256(reinterpret_cast<const __m256i*>(ir)),
            _mm256_load_si256(reinterpret_cast<const __m256i*>(dim))};
}

// Sampler::get1d at dimensions d.
SNOWFX_DRAW_TARGET inline __m256 get1d_x8(const Lanes8& l, __m256i d) {
    const __m512i h = dimension_hash_x8(l.seed, d);
    const __m256i i = reverse_x8(lk_x8(l.index, low32(h)));
    return to_unit_x8(reverse_x8(lk_x8(i, high32(h))));
}

// Sampler::get2d at dimensions d, d + 1: x and y.
SNOWFX_DRAW_TARGET inline void get2d_x8(const Lanes8& l, __m256i d, __m256* vx, __m256* vy) {
    const __m512i h = dimension_hash_x8(l.seed, d);
    const __m256i i = reverse_x8(lk_x8(l.index, low32(h)));
    const __m256i h2 = low32(mix64_x8(h));
    *vx = to_unit_x8(reverse_x8(lk_x8(i, high32(h))));
    *vy = to_unit_x8(reverse_x8(lk_x8(sobol1_reversed_x8(i), h2)));
}

SNOWFX_DRAW_TARGET inline void store_2d_x8(__m256 vx, __m256 vy, glm::vec2* u2) {
    alignas(32) float x[8], y[8];
    _mm256_store_ps(x, vx);
    _mm256_store_ps(y, vy);
    for (int k = 0; k < 8; ++k) u2[k] = {x[k], y[k]};
}

// Eight lanes of draw_1d_2d.
SNOWFX_DRAW_TARGET void draw_1d_2d_x8(Sampler* const* s, float* u1, glm::vec2* u2) {
    const Lanes8 l = load_lanes_x8(s, 3);
    _mm256_storeu_ps(u1, get1d_x8(l, l.dim));
    __m256 vx, vy;
    get2d_x8(l, _mm256_add_epi32(l.dim, _mm256_set1_epi32(1)), &vx, &vy);
    store_2d_x8(vx, vy, u2);
}

// Eight lanes of draw_1d.
SNOWFX_DRAW_TARGET void draw_1d_x8(Sampler* const* s, float* u1) {
    const Lanes8 l = load_lanes_x8(s, 1);
    _mm256_storeu_ps(u1, get1d_x8(l, l.dim));
}

// Eight lanes of draw_2d.
SNOWFX_DRAW_TARGET void draw_2d_x8(Sampler* const* s, glm::vec2* u2) {
    const Lanes8 l = load_lanes_x8(s, 2);
    __m256 vx, vy;
    get2d_x8(l, l.dim, &vx, &vy);
    store_2d_x8(vx, vy, u2);
}

}  // namespace

bool batch_draws_vectorized() { return cpu_has_vector_draws() && !g_force_scalar.load(std::memory_order_relaxed); }
void force_scalar_batch_draws(bool force_scalar) { g_force_scalar.store(force_scalar); }

void draw_1d_2d(int n, Sampler* const* s, float* u1, glm::vec2* u2) {
    int k = 0;
    if (batch_draws_vectorized())
        for (; k + 8 <= n; k += 8) draw_1d_2d_x8(s + k, u1 + k, u2 + k);
    for (; k < n; ++k) {
        u1[k] = s[k]->get1d();
        u2[k] = s[k]->get2d();
    }
}

void draw_1d(int n, Sampler* const* s, float* u1) {
    int k = 0;
    if (batch_draws_vectorized())
        for (; k + 8 <= n; k += 8) draw_1d_x8(s + k, u1 + k);
    for (; k < n; ++k) u1[k] = s[k]->get1d();
}

void draw_2d(int n, Sampler* const* s, glm::vec2* u2) {
    int k = 0;
    if (batch_draws_vectorized())
        for (; k + 8 <= n; k += 8) draw_2d_x8(s + k, u2 + k);
    for (; k < n; ++k) u2[k] = s[k]->get2d();
}

}  // namespace snowfx::render
