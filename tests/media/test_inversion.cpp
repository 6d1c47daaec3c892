// Artist mode: the van de Hulst / d'Eon inversion must give a medium whose
// measured diffuse albedo (index-matched half-space, uniform illumination)
// is the target colour. Tolerance: 3 standard errors of the estimate plus
// the fit's documented accuracy of 5e-4 (Hitchhiker's Guide Eq. 53.7 at
// g = 0..0.89), plus the energy measured lost at the bounce cap. Chromatic
// mean free paths exercise the hero-channel MIS: the half-space albedo does
// not depend on d, so every channel must still land on its c.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>
#include <algorithm>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {
constexpr double kFitAccuracy = 5e-4;

// Sample count from the standard error wanted on the darkest channel
// (a walk returns ~0 or ~1: var ~ c(1-c)); chromatic MIS adds variance,
// which the se check below catches.
void check(const glm::dvec3& color, const glm::dvec3& mfp, double g, uint64_t seed, double se_limit = 2.5e-3) {
    MediumCoefficients m = artist_coefficients({color, mfp, g});
    HalfSpaceBoundary half;
    WalkSettings settings;
    settings.max_bounces = 1 << 20;  // c = 0.99 walks are long; keep the cap loss far below the se
    const double se_goal = 1.2e-3;
    double var = 0;
    for (int c = 0; c < 3; ++c) var = std::max(var, color[c] * (1 - color[c]));
    int n = int(var / (se_goal * se_goal));
    Estimate e = estimate_albedo(m, settings, half, Incidence::Diffuse, n, seed);
    for (int c = 0; c < 3; ++c) {
        double lo = e.mean[c] - 3.0 * e.se[c] - kFitAccuracy;
        double hi = e.mean[c] + e.lost()[c] + 3.0 * e.se[c] + kFitAccuracy;
        EXPECT_GE(color[c], lo) << "g=" << g << " c=" << color[c] << " measured " << e.mean[c] << " se " << e.se[c];
        EXPECT_LE(color[c], hi) << "g=" << g << " c=" << color[c] << " measured " << e.mean[c] << " se " << e.se[c];
        EXPECT_LT(e.lost()[c], 3e-4) << "cap loss too large for the test to mean anything";
        EXPECT_LT(e.se[c], se_limit) << "too few samples for the test to mean anything";
    }
}
}  // namespace

TEST(ArtistInversion, MeasuredAlbedoIsTargetColourIsotropic) {
    check({0.5, 0.8, 0.95}, {1e-3, 1e-3, 1e-3}, 0.0, 1);
}

TEST(ArtistInversion, MeasuredAlbedoIsTargetColourBrightSnowG05) {
    check({0.85, 0.93, 0.99}, {1e-3, 1e-3, 1e-3}, 0.5, 2);
}

TEST(ArtistInversion, MeasuredAlbedoIsTargetColourG089) {
    check({0.5, 0.8, 0.95}, {1e-3, 1e-3, 1e-3}, 0.89, 3);
}

TEST(ArtistInversion, ChromaticMeanFreePathsStillGiveTargetColour) {
    // One-sample MIS over channels: in long walks the per-channel path-pdf
    // ratios drift apart and single weights spread (up to 3x the mean), so
    // the standard error is ~2.5x that of grey extinction for the same N.
    // (c up to 0.95 here: c = 0.99 walks are covered with grey extinction above
    // and would make this test take minutes.)
    check({0.7, 0.9, 0.95}, {2e-3, 1e-3, 0.5e-3}, 0.85, 4, 4e-3);
    check({0.95, 0.8, 0.5}, {0.5e-3, 2e-3, 1e-3}, 0.3, 5, 4e-3);
}

TEST(ArtistInversion, FitRoundTripAndIsotropicReference) {
    // The fit reproduces the exact isotropic half-space albedos (its own accuracy claim).
    const double omega[] = {0.9, 0.99, 0.999}, exact[] = {0.478024, 0.794564, 0.929713};
    for (int i = 0; i < 3; ++i) {
        MediumCoefficients m = artist_coefficients({glm::dvec3(exact[i]), glm::dvec3(1.0), 0.0});
        EXPECT_NEAR(m.albedo.x, omega[i], 2e-3) << "c=" << exact[i];
    }
    for (double c : {0.3, 0.5, 0.8, 0.95, 0.999})
        EXPECT_NEAR(albedo_from_vdh_s(vdh_s_from_albedo(c)), c, 1e-12);
}
