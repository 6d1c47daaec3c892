// Inline single-precision sin/cos and atan2 for the per-bounce warps and the
// environment-map lookups (acos there is atan2(sin θ, cos θ)): libm's calls
// cost a call, a range reduction for any argument and special-case handling
// the renderer never needs. These are the Cephes single-precision
// approximations (S. L. Moshier): polynomials on the reduced range, about
// 1-2 ulp from the true value for the arguments used here (|x| up to a few
// multiples of 2π; tests/render/test_fast_trig.cpp measures the error).
// sincos is written once, over the float type, in simd8.h (its batches use
// the same kernel); this is its scalar name.
#pragma once

#include "render/perf/simd8.h"
#include "snowfx/common/constants.h"

#include <cmath>

namespace snowfx::render::fast {

// sin(x) and cos(x): simd::sincos at F = float (branch-free quadrant).
inline void sincos(float x, float* s, float* c) { simd::sincos(x, s, c); }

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
    if (x < 0) a = snowfx::common::kPiF - a;
    return std::copysign(a, y);
}

}  // namespace snowfx::render::fast
