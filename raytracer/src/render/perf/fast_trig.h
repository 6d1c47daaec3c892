// Inline single-precision sin/cos and atan2 for the per-bounce warps and the
// environment-map lookups (acos there is atan2(sin θ, cos θ)): libm's calls
// cost a call, a range reduction for any argument and special-case handling
// the renderer never needs. These are the Cephes single-precision
// approximations (S. L. Moshier): polynomials on the reduced range, about
// 1-2 ulp from the true value for the arguments used here (|x| up to a few
// multiples of 2π; tests/render/test_fast_trig.cpp measures the error).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace snowfx::render::fast {

// Branch-free selection for sincos's quadrant (random per call: faster than
// a switch). atan2 keeps its branches: they measured faster than computing
// both sides (figures: docs/renderer.md, "Measured choices").
inline uint32_t bits(float x) { uint32_t b; std::memcpy(&b, &x, 4); return b; }
inline float from_bits(uint32_t b) { float x; std::memcpy(&x, &b, 4); return x; }
inline float select(bool c, float a, float b) {
    const uint32_t m = 0u - uint32_t(c);
    return from_bits((bits(a) & m) | (bits(b) & ~m));
}

// sin(x) and cos(x); x reduced by multiples of π/2 in three parts (exact for
// |x| < 2^13 or so, far beyond what sampling needs).
inline void sincos(float x, float* s, float* c) {
    // Nearest multiple of π/2 by truncation (SSE2 cvttss2si; nearbyint is a libm call without SSE4.1).
    const float q = x * 0.63661977236758134f;  // 2/π
    const int k = int(q + select(q >= 0, 0.5f, -0.5f));
    const float kf = float(k);
    const float r = ((x - kf * 1.5703125f) - kf * 4.837512969970703125e-4f) - kf * 7.549789954891882e-8f;
    const float z = r * r;
    const float sr = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
    const float cr = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
                     0.5f * z + 1.0f;
    // Quadrant k: odd swaps sin and cos; sin is negated in quadrants 2, 3, cos in 1, 2.
    const bool odd = k & 1;
    *s = from_bits(bits(select(odd, cr, sr)) ^ (uint32_t(k & 2) << 30));
    *c = from_bits(bits(select(odd, sr, cr)) ^ (uint32_t((k + 1) & 2) << 30));
}

// atan(t) for t in [0, 1] (Cephes atanf: reduced to |t'| <= tan(π/8)).
// (A branch here measures faster than computing both sides: it saves a division.)
inline float atan_unit(float t) {
    float base = 0;
    if (t > 0.4142135623730950f) {  // tan(π/8)
        base = 0.78539816339744831f;
        t = (t - 1) / (t + 1);
    }
    const float z = t * t;
    return base + ((((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) *
                       z * t + t);
}

// atan2(y, x) in [-π, π]; atan2(0, 0) = 0.
inline float atan2(float y, float x) {
    const float ax = std::abs(x), ay = std::abs(y);
    const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    if (hi == 0) return 0;
    float a = atan_unit(lo / hi);
    if (ay > ax) a = 1.57079632679489662f - a;
    if (x < 0) a = 3.14159265358979324f - a;
    return std::copysign(a, y);
}

}  // namespace snowfx::render::fast
