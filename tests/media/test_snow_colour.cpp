// Why thin snow edges glow blue: ice absorbs ~100x more red than blue
// (Warren & Brandt 2008), so light that has crossed a layer of snow — what
// a lit edge or a thin cap shows — has travelled far and lost red, while
// the light reflected near the surface stays white. For fresh snow (the
// physical preset): the transmitted light is bluer than the reflected
// light, and more so through a thicker layer.
#include "media/analytic_boundary.h"
#include "media/random_walk.h"
#include "media/snow_optics.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::media;

namespace {

// Per walk, blue minus red of the weight leaving through the top and
// through the bottom of a slab, and the red totals (channels of one walk
// are correlated: the paired difference has the small s.e.).
struct Colour { double red_top = 0, red_bottom = 0, tilt_top = 0, tilt_bottom = 0, se_top = 0, se_bottom = 0; };

Colour slab_colour(double thickness, int n, uint64_t seed) {
    const MediumCoefficients m = physical_coefficients(snow_preset("fresh"));
    const SlabBoundary slab(thickness);
    const WalkSettings settings;
    double rt = 0, rb = 0, dt = 0, db = 0, qt = 0, qb = 0;
    for (int i = 0; i < n; ++i) {
        Rng rng(mix_seed(seed, uint64_t(i)));
        const double r = std::sqrt(rng.uniform()), phi = 2 * snowfx::common::kPi * rng.uniform();
        const glm::dvec3 dir(r * std::cos(phi), -std::sqrt(1 - r * r), r * std::sin(phi));  // diffuse sky light
        const WalkResult w = random_walk(m, settings, glm::dvec3(0.0), dir, slab, rng);
        if (!w.exited) continue;
        const double d = w.weight.z - w.weight.x;
        if (w.normal.y > 0) rt += w.weight.x, dt += d, qt += d * d;
        else rb += w.weight.x, db += d, qb += d * d;
    }
    Colour c;
    c.red_top = rt / n, c.red_bottom = rb / n;
    c.tilt_top = dt / n, c.tilt_bottom = db / n;
    c.se_top = std::sqrt(std::max(qt / n - c.tilt_top * c.tilt_top, 0.0) / n);
    c.se_bottom = std::sqrt(std::max(qb / n - c.tilt_bottom * c.tilt_bottom, 0.0) / n);
    return c;
}

}  // namespace

TEST(SnowColour, TransmittedLightIsBluerThanReflectedAndBluerWithDepth) {
    const Colour thin = slab_colour(0.01, 40000, 3), thick = slab_colour(0.05, 40000, 5);
    for (const Colour* c : {&thin, &thick}) {
        ASSERT_GT(c->red_bottom, 0.0);
        // Blue excess of the transmitted light, relative: (B - R) / R.
        const double blue_t = c->tilt_bottom / c->red_bottom, se_t = c->se_bottom / c->red_bottom;
        const double blue_r = c->tilt_top / c->red_top, se_r = c->se_top / c->red_top;
        EXPECT_GT(blue_t, 4 * se_t) << "transmitted light is not bluer than red";
        EXPECT_GT(blue_t - blue_r, 4 * std::sqrt(se_t * se_t + se_r * se_r)) << "transmitted not bluer than reflected";
    }
    const double bt = thin.tilt_bottom / thin.red_bottom, bk = thick.tilt_bottom / thick.red_bottom;
    const double se = std::hypot(thin.se_bottom / thin.red_bottom, thick.se_bottom / thick.red_bottom);
    EXPECT_GT(bk - bt, 4 * se) << "5 cm of snow should tint more than 1 cm: " << bk << " vs " << bt;
    RecordProperty("blue_excess_1cm", std::to_string(bt));
    RecordProperty("blue_excess_5cm", std::to_string(bk));
}
