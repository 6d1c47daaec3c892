// Eight float lanes as one value, for kernels that run a batch of the
// wavefront's lanes in SIMD (GCC/Clang vector extensions: arithmetic and
// comparisons are lane-wise, one AVX instruction each for x86-64-v3, two
// SSE ones for plain x86-64). Written explicitly because the compiler's
// auto-vectoriser gives up on loops whose scalar form has branches
// (min/max, Fresnel's total internal reflection, the lobe choice).
// Each function is the lane-wise form of the scalar one named beside it,
// with the same operations in the same order.
//
// A kernel is written once, as a template over its float type F (float or
// f8, as Mitsuba 3 writes its plugins over Float): the helpers below have a
// float overload beside each f8 one, so the same source compiles to scalar
// code for one lane and to vector code for eight, with the same IEEE
// operations in the same order (docs/renderer.md, "Writing a kernel once").
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace snowfx::render::simd {

typedef float f8 __attribute__((vector_size(32)));
typedef int32_t i8 __attribute__((vector_size(32)));   // masks: -1 true, 0 false
typedef uint32_t u8 __attribute__((vector_size(32)));

inline f8 splat(float x) { return f8{x, x, x, x, x, x, x, x}; }
inline f8 load(const float* p) { f8 v; std::memcpy(&v, p, sizeof v); return v; }
inline void store(float* p, f8 v) { std::memcpy(p, &v, sizeof v); }

// The mask a comparison of two F gives: bool for float, i8 for f8.
template <class F>
using mask_t = decltype(F{} < F{});

// The constant x in every lane of an F.
template <class F>
inline F broadcast(float x) {
    if constexpr (std::is_same_v<F, float>) return x;
    else return splat(x);
}

// The scalar twins of the lane-wise helpers below (float, bool masks).
// select is branch-free: the lane-dependent choices it makes (sincos's
// quadrant, the disc's wedge) are random per call, and a mispredicted
// branch cost more than the rest of the warp (perf).
inline uint32_t bits(float x) { uint32_t b; std::memcpy(&b, &x, 4); return b; }
inline float from_bits(uint32_t b) { float x; std::memcpy(&x, &b, 4); return x; }
inline float select(bool m, float a, float b) {
    const uint32_t k = 0u - uint32_t(m);
    return from_bits((bits(a) & k) | (bits(b) & ~k));
}
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return a < b ? b : a; }
inline float abs(float a) { return std::abs(a); }
inline float sqrt(float a) { return std::sqrt(a); }
// a·b + c rounded once (IEEE fused multiply-add), in both types: a kernel
// spells every product that feeds a sum with it, so the compiler has no
// contraction of a * b + c left to choose differently for a float and an
// f8 (docs/renderer.md, "Writing a kernel once"). c - a·b is fmadd(-a, b, c).
inline float fmadd(float a, float b, float c) { return std::fma(a, b, c); }

// m ? a : b per lane (m from a comparison).
inline f8 select(i8 m, f8 a, f8 b) { return m ? a : b; }
// std::min, std::max (b < a ? b : a, a < b ? b : a: the same lane for NaN).
inline f8 min(f8 a, f8 b) { return b < a ? b : a; }
inline f8 max(f8 a, f8 b) { return a < b ? b : a; }
inline f8 abs(f8 a) { return f8(u8(a) & 0x7fffffffu); }
// std::min and std::clamp of integer lanes.
inline i8 min(i8 a, i8 b) { return b < a ? b : a; }
inline i8 clamp(i8 v, i8 lo, i8 hi) { return v < lo ? lo : (hi < v ? hi : v); }
// Integer lanes beside an F (int32_t for a float, i8 for an f8) and their
// scalar twins: truncation to integer and back, 1 where a mask is true.
template <class F>
using int_t = std::conditional_t<std::is_same_v<F, float>, int32_t, i8>;
inline int32_t to_int(float x) { return int32_t(x); }
inline i8 to_int(f8 x) { return __builtin_convertvector(x, i8); }
inline float to_float(int32_t x) { return float(x); }
inline f8 to_float(i8 x) { return __builtin_convertvector(x, f8); }
inline int32_t ones(bool m) { return m; }
inline int32_t ones(int m) { return m != 0; }
inline i8 ones(i8 m) { return m & 1; }
inline int32_t min(int32_t a, int32_t b) { return b < a ? b : a; }
inline int32_t clamp(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (hi < v ? hi : v); }
inline f8 fmadd(f8 a, f8 b, f8 c) {
#if defined(__FMA__)
    return __builtin_ia32_vfmaddps256(a, b, c);
#else
    for (int i = 0; i < 8; ++i) a[i] = std::fma(a[i], b[i], c[i]);
    return a;
#endif
}
inline f8 sqrt(f8 a) {
#if defined(__AVX__)
    return __builtin_ia32_sqrtps256(a);
#else
    for (int i = 0; i < 8; ++i) a[i] = std::sqrt(a[i]);
    return a;
#endif
}

// v with its sign flipped where bit 1 of b is set (sincos's quadrant).
inline float flip_sign(float v, int32_t b) { return from_bits(bits(v) ^ (uint32_t(b & 2) << 30)); }
inline f8 flip_sign(f8 v, i8 b) { return f8(u8(v) ^ (u8(b & 2) << 30)); }

// Products feeding sums, spelled (one rounding each, in both types).
// a · b of 3-vectors given by components: (ax bx + ay by) + az bz.
template <class F>
inline F dot3(F ax, F ay, F az, F bx, F by, F bz) {
    return fmadd(az, bz, fmadd(ay, by, ax * bx));
}
// 1 - x² - y², the z² of a unit vector (x, y, z).
template <class F>
inline F one_minus_squares(F x, F y) {
    return fmadd(-y, y, fmadd(-x, x, broadcast<F>(1.0f)));
}

// sin(x) and cos(x), one lane (F = float) or eight (F = f8): the Cephes
// single-precision approximations (S. L. Moshier), polynomials on x reduced
// by multiples of π/2 in three parts (exact for |x| < 2^13 or so, far beyond
// what sampling needs); about 1-2 ulp from the true value for the arguments
// used here (tests/render/test_fast_trig.cpp measures the error). Every
// product feeding a sum is one fmadd: the reduction x - k·π/2 is then the
// FMA form of Cody and Waite's (each step exact but its last rounding), the
// polynomials Horner steps.
template <class F>
inline void sincos(F x, F* s, F* c) {
    // Nearest multiple of π/2 by truncation (cvttss2si; nearbyint is a libm call without SSE4.1).
    const F q = x * 0.63661977236758134f;  // 2/π
    const int_t<F> k = to_int(q + select(q >= 0.0f, broadcast<F>(0.5f), broadcast<F>(-0.5f)));
    const F kf = to_float(k);
    const F r = fmadd(-kf, broadcast<F>(7.549789954891882e-8f),
                      fmadd(-kf, broadcast<F>(4.837512969970703125e-4f), fmadd(-kf, broadcast<F>(1.5703125f), x)));
    const F z = r * r;
    const F ps = fmadd(fmadd(broadcast<F>(-1.9515295891e-4f), z, broadcast<F>(8.3321608736e-3f)), z,
                       broadcast<F>(-1.6666654611e-1f));
    const F sr = fmadd(ps * z, r, r);
    const F pc = fmadd(fmadd(broadcast<F>(2.443315711809948e-5f), z, broadcast<F>(-1.388731625493765e-3f)), z,
                       broadcast<F>(4.166664568298827e-2f));
    const F cr = fmadd(pc * z, z, -0.5f * z) + 1.0f;  // 0.5 z is exact
    // Quadrant k: odd swaps sin and cos; sin is negated in quadrants 2, 3, cos in 1, 2.
    const auto odd = (k & 1) != 0;
    *s = flip_sign(select(odd, cr, sr), k);
    *c = flip_sign(select(odd, sr, cr), k + 1);
}

// sample_concentric_disk (sampling.h) of u = (ux, uy): one lane (F = float)
// or eight (F = f8).
template <class F>
inline void concentric_disk(F ux, F uy, F* px, F* py) {
    const F dx = 2.0f * ux - 1.0f, dy = 2.0f * uy - 1.0f;  // 2u exact: nothing to fuse
    const auto x_wedge = abs(dx) > abs(dy);
    const F r = select(x_wedge, dx, dy);
    const F t = select(x_wedge, dy, dx) / r;
    const F pi4 = broadcast<F>(0.78539816339744831f);
    F sn, cs;
    sincos(select(x_wedge, pi4 * t, fmadd(-pi4, t, broadcast<F>(1.57079632679489662f))), &sn, &cs);  // π/4 t, π/2 - π/4 t
    const auto centre = (dx == 0.0f) & (dy == 0.0f);
    *px = select(centre, broadcast<F>(0.0f), r * cs);
    *py = select(centre, broadcast<F>(0.0f), r * sn);
}

// Runs body(base, m, m8) over the lanes [0, n) in chunks of at most `chunk`
// (a multiple of 8): lanes [base, base + m), m8 = m rounded up to a
// multiple of 8. A kernel runs whole vectors with the chunk's last lane
// repeated into the padding, so a lone lane takes a batch's instructions
// and gets its result bit for bit.
template <int chunk, class Body>
void for_chunks(int n, Body&& body) {
    static_assert(chunk % 8 == 0, "whole vectors");
    for (int base = 0; base < n; base += chunk) {
        const int m = n - base < chunk ? n - base : chunk;
        body(base, m, (m + 7) & ~7);
    }
}

}  // namespace snowfx::render::simd
