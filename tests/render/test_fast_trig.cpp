// The inline trig of render/perf/fast_trig.h against libm in double precision,
// over the arguments the warps and the environment map use (and beyond):
// errors are measured relative to the float spacing at the result (ulp) or,
// near zero, absolutely.
#include "render/perf/fast_trig.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace snowfx::render;

namespace {

// Error of `got` against the exact `want`, in units of the float spacing
// near max(|want|, 2^-10) (so near-zero results count an absolute 1e-10 as tiny).
double ulp_error(float got, double want) {
    const double scale = std::max(std::abs(want), 0x1p-10);
    const double ulp = std::ldexp(1.0, std::ilogb(scale) - 23);
    return std::abs(double(got) - want) / ulp;
}

}  // namespace

TEST(FastTrig, SinCosWithinFewUlpOverSeveralTurns) {
    double worst_s = 0, worst_c = 0;
    const int n = 400000;
    for (int i = 0; i <= n; ++i) {
        const float x = float(-4 * snowfx::common::kPi + 8 * snowfx::common::kPi * i / n);
        float s, c;
        fast::sincos(x, &s, &c);
        worst_s = std::max(worst_s, ulp_error(s, std::sin(double(x))));
        worst_c = std::max(worst_c, ulp_error(c, std::cos(double(x))));
    }
    EXPECT_LT(worst_s, 4.0);
    EXPECT_LT(worst_c, 4.0);
    // Exact at the quadrant points the warps meet (φ = 0, π/2 ...), up to the float value of π/2.
    float s, c;
    fast::sincos(0.0f, &s, &c);
    EXPECT_EQ(s, 0.0f);
    EXPECT_EQ(c, 1.0f);
}

TEST(FastTrig, Atan2WithinFewUlpInEveryQuadrant) {
    double worst = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * snowfx::common::kPi * (i + 0.37) / n;
        for (double r : {1e-3, 1.0, 7.5}) {
            const float y = float(r * std::sin(a)), x = float(r * std::cos(a));
            worst = std::max(worst, ulp_error(fast::atan2(y, x), std::atan2(double(y), double(x))));
        }
    }
    EXPECT_LT(worst, 4.0);
    EXPECT_EQ(fast::atan2(0.0f, 0.0f), 0.0f);
    EXPECT_EQ(fast::atan2(0.0f, 1.0f), 0.0f);
    EXPECT_NEAR(fast::atan2(1.0f, 0.0f), float(snowfx::common::kPi / 2), 1e-7f);
    EXPECT_NEAR(fast::atan2(0.0f, -1.0f), float(snowfx::common::kPi), 1e-6f);
    EXPECT_NEAR(fast::atan2(-1.0f, -1.0f), float(-3 * snowfx::common::kPi / 4), 1e-6f);
}

TEST(FastTrig, Atan2OfSinCosIsTheAcosOfTheEnvironmentLookup) {
    // The environment map finds θ = acos(y) of a unit direction as atan2(√(x²+z²), y).
    double worst = 0;
    for (int i = 0; i <= 10000; ++i) {
        const double y = -1 + 2.0 * i / 10000;
        const double s = std::sqrt(std::max(0.0, 1 - y * y));
        const float theta = fast::atan2(float(s), float(y));
        worst = std::max(worst, ulp_error(theta, std::atan2(double(float(s)), double(float(y)))));
    }
    EXPECT_LT(worst, 4.0);
}
