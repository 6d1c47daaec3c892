// The exact half-space answers (Chandrasekhar H-function, docs/render-tests.md):
// an isotropic, index-matched medium under a uniform sky of radiance 1. A slab
// of optical depth 1000 stands for the half-space. The reference must lie
// within 3 standard errors of the estimate, widened on the low side of the
// estimate by the energy measured lost at the bounce cap.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {

struct Case { double omega, pixel_down, diffuse_albedo; };
const Case kCases[] = {{0.9, 0.414947, 0.478024}, {0.99, 0.752721, 0.794564}, {0.999, 0.912845, 0.929713}};

void expect_reference(const Estimate& e, double ref, const char* what, double omega) {
    for (int c = 0; c < 3; ++c) {
        double lo = e.mean[c] - 3.0 * e.se[c];
        double hi = e.mean[c] + e.lost()[c] + 3.0 * e.se[c];
        EXPECT_GE(ref, lo) << what << " omega=" << omega << " channel " << c << " estimate " << e.mean[c]
                           << " se " << e.se[c];
        EXPECT_LE(ref, hi) << what << " omega=" << omega << " channel " << c << " estimate " << e.mean[c]
                           << " se " << e.se[c] << " cap loss " << e.lost()[c];
        // The tolerance must stay meaningful: the cap loss small against the test's resolution.
        EXPECT_LT(e.lost()[c], 3.0 * e.se[c]) << what << " omega=" << omega;
    }
}

}  // namespace

TEST(HalfSpace, PixelLookingStraightDown) {
    SlabBoundary slab(1000.0);  // sigma_t = 1: optical depth 1000
    WalkSettings settings;      // production defaults (cap 4096)
    for (const Case& k : kCases) {
        Estimate e = estimate_albedo(isotropic(k.omega), settings, slab, Incidence::Normal, 100000, 1);
        RecordProperty("pixel_down_" + std::to_string(k.omega), std::to_string(e.mean.x));
        expect_reference(e, k.pixel_down, "pixel looking down", k.omega);
    }
}

TEST(HalfSpace, DiffuseAlbedoUnderUniformIllumination) {
    SlabBoundary slab(1000.0);
    WalkSettings settings;
    for (const Case& k : kCases) {
        Estimate e = estimate_albedo(isotropic(k.omega), settings, slab, Incidence::Diffuse, 100000, 2);
        expect_reference(e, k.diffuse_albedo, "diffuse albedo", k.omega);
    }
}

TEST(HalfSpace, ScaleInvarianceOfSigmaT) {
    // The half-space albedo does not depend on sigma_t: snow's 3000 / m gives the same as 1 / m.
    HalfSpaceBoundary half;
    WalkSettings settings;
    Estimate a = estimate_albedo(isotropic(0.99, 3000.0), settings, half, Incidence::Normal, 50000, 3);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.mean[c], 0.752721, 3.0 * a.se[c] + a.lost()[c]);
}
