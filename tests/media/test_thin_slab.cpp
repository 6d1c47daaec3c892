// Thin geometry: walks leave through the back as well as the front. A pure
// absorber (omega = 0) slab has the exact Beer–Lambert transmissions of
// docs/render-tests.md; a conservative slab returns all energy, split
// between the two faces.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {
struct Split { double transmitted = 0, reflected = 0, se_t = 0; };

Split measure(const MediumCoefficients& m, double thickness, Incidence inc, int n, uint64_t seed) {
    SlabBoundary slab(thickness);
    WalkSettings settings;
    Split s;
    double sq = 0;
    for (int i = 0; i < n; ++i) {
        Rng rng(mix_seed(seed, uint64_t(i)));
        glm::dvec3 dir(0, -1, 0);
        if (inc == Incidence::Diffuse) {
            double r = std::sqrt(rng.uniform()), phi = 2.0 * snowfx::common::kPi * rng.uniform();
            dir = glm::dvec3(r * std::cos(phi), -std::sqrt(1.0 - r * r), r * std::sin(phi));
        }
        WalkResult w = random_walk(m, settings, glm::dvec3(0.0), dir, slab, rng);
        if (!w.exited) continue;
        bool back = w.normal.y < 0.0;
        EXPECT_NEAR(w.point.y, back ? -thickness : 0.0, 1e-12);
        (back ? s.transmitted : s.reflected) += w.weight.x;
        if (back) sq += w.weight.x * w.weight.x;
    }
    s.transmitted /= n;
    s.reflected /= n;
    s.se_t = std::sqrt(std::max(sq / n - s.transmitted * s.transmitted, 0.0) / n);
    return s;
}
}  // namespace

TEST(ThinSlab, PureAbsorberMatchesBeerLambert) {
    const double tau[] = {0.1, 0.5, 1.0, 2.0};
    const double collimated[] = {0.904837, 0.606531, 0.367879, 0.135335};
    const double diffuse[] = {0.832583, 0.443209, 0.219384, 0.060267};
    for (int i = 0; i < 4; ++i) {
        MediumCoefficients m = isotropic(0.0, tau[i] / 0.01);  // 1 cm slab
        Split a = measure(m, 0.01, Incidence::Normal, 100000, 20 + i);
        EXPECT_NEAR(a.transmitted, collimated[i], 3.0 * a.se_t + 1e-12) << "tau=" << tau[i];
        EXPECT_EQ(a.reflected, 0.0);
        Split b = measure(m, 0.01, Incidence::Diffuse, 100000, 30 + i);
        EXPECT_NEAR(b.transmitted, diffuse[i], 3.0 * b.se_t) << "tau=" << tau[i];
    }
}

TEST(ThinSlab, ConservativeSlabSplitsAllEnergyBetweenFaces) {
    MediumCoefficients m = isotropic(1.0, 100.0);
    m.g = 0.85;
    Split s = measure(m, 0.02, Incidence::Diffuse, 50000, 40);  // optical depth 2
    EXPECT_GT(s.transmitted, 0.3);  // a thin lit edge glows through
    EXPECT_NEAR(s.transmitted + s.reflected, 1.0, 1e-12);
}
