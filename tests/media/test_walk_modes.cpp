// The random walk's two modes (random_walk.h, docs/random-walk.md) on an
// index-matched half-space of a Henyey–Greenstein medium, seen at normal
// incidence (the pixel looking straight down under a uniform sky):
//   - exact (HG throughout) reproduces the adding–doubling value
//     (half_space_reference.h) within 3 standard errors, for g = 0.5 and 0.89;
//   - fast (the default: HG for 9 events, then the similarity-reduced
//     isotropic medium) is biased: measured against the exact mode where the
//     bias is large (g = 0.95), and against the exact value where snow lives
//     (g = 0.89), agreeing with the figure the docs state.
#include "half_space_reference.h"
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {

MediumCoefficients hg(double omega, double g) {
    MediumCoefficients m = isotropic(omega);
    m.g = g;
    return m;
}

WalkSettings mode(WalkMode m, double g) { return walk_settings(m, WalkSettings().max_bounces, g); }

}  // namespace

TEST(WalkModes, ExactWalkMatchesTheAddingDoublingHalfSpace) {
    HalfSpaceBoundary half;
    for (double g : {0.5, 0.89}) {
        const double exact = half_space_reflectance(0.99, g).normal;
        const Estimate e = estimate_albedo(hg(0.99, g), mode(WalkMode::Exact, g), half, Incidence::Normal, 100000, 21);
        EXPECT_GE(exact, e.mean.x - 3 * e.se.x) << "g " << g << ": " << e.mean.x << " se " << e.se.x;
        EXPECT_LE(exact, e.mean.x + e.lost().x + 3 * e.se.x) << "g " << g << ": " << e.mean.x << " se " << e.se.x;
        EXPECT_LT(e.lost().x, e.se.x) << "the cap must not matter here";
        RecordProperty("exact_g" + std::to_string(g), std::to_string(e.mean.x));
    }
}

TEST(WalkModes, FastWalkIsBiasedAgainstTheExactMode) {
    // g = 0.95, omega = 0.99: the switch after 9 events, while the direction still remembers
    // 0.95^9 = 63 % of the incident one, raises the reflectance by 3.8 % (docs/random-walk.md).
    HalfSpaceBoundary half;
    const double g = 0.95;
    const Estimate fast = estimate_albedo(hg(0.99, g), mode(WalkMode::Fast, g), half, Incidence::Normal, 200000, 22);
    const Estimate exact = estimate_albedo(hg(0.99, g), mode(WalkMode::Exact, g), half, Incidence::Normal, 100000, 23);
    const double diff = fast.mean.x - exact.mean.x, se = std::hypot(fast.se.x, exact.se.x);
    EXPECT_GT(diff, 5 * se) << "fast " << fast.mean.x << " exact " << exact.mean.x;
    EXPECT_NEAR(diff / exact.mean.x, 0.038, 3 * se / exact.mean.x + 0.0006) << "relative bias against the docs' 3.8 %";
    RecordProperty("bias_g0.95", std::to_string(diff / exact.mean.x));
}

TEST(WalkModes, FastWalkBiasIsTheDocumentedOneForSnow) {
    // g = 0.89, omega = 0.99: docs/random-walk.md states +0.37 % +- 0.04 % (4e6 walks).
    HalfSpaceBoundary half;
    const double g = 0.89, documented = 0.0037, documented_se = 0.0004;
    const double exact = half_space_reflectance(0.99, g).normal;
    const Estimate fast = estimate_albedo(hg(0.99, g), mode(WalkMode::Fast, g), half, Incidence::Normal, 1000000, 24);
    const double bias = fast.mean.x / exact - 1, se = fast.se.x / exact;
    EXPECT_NEAR(bias, documented, 3 * std::hypot(se, documented_se)) << "fast " << fast.mean.x << " exact " << exact;
    RecordProperty("bias_g0.89", std::to_string(bias));
}
