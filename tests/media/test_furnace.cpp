// Furnace tests of the walk: with omega = 1 and an index-matched boundary
// every walk that is not capped comes out with weight exactly 1 (grey
// extinction), so the image is 1 up to the measured cap deficit; with
// omega < 1 no sample exceeds 1. With chromatic extinction (hero-channel
// MIS) single samples vary but the mean per channel stays 1.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {
const glm::dvec3 kCentre(0.0, -1.0, 0.0);  // unit sphere whose top is the entry point (0,0,0)
}

TEST(Furnace, ConservativeSphereEverySampleIsOneUpToTheCap) {
    SphereBoundary sphere(kCentre, 1.0);
    WalkSettings settings;
    settings.max_bounces = 1024;
    for (double g : {0.0, 0.85}) {
        MediumCoefficients m = isotropic(1.0, 200.0);  // optical radius 200: long walks, some capped
        m.g = g;
        const int n = 20000;
        WalkStats stats;
        double sum = 0.0;
        for (int i = 0; i < n; ++i) {
            Rng rng(mix_seed(5, uint64_t(i)));
            WalkResult w = random_walk(m, settings, glm::dvec3(0.0), glm::dvec3(0, -1, 0), sphere, rng);
            stats.add(w);
            sum += w.weight.x;
            if (w.capped) {
                for (int c = 0; c < 3; ++c) ASSERT_EQ(w.capped_weight[c], 1.0);
                continue;
            }
            ASSERT_TRUE(w.exited) << "walk " << i << " neither exited nor was capped";
            for (int c = 0; c < 3; ++c) ASSERT_EQ(w.weight[c], 1.0) << "walk " << i;
            ASSERT_NEAR(glm::length(w.point - kCentre), 1.0, 1e-9);
        }
        // Mean = 1 - measured cap deficit, exactly.
        EXPECT_NEAR(sum / n + stats.capped_weight.x / n, 1.0, 1e-12);
        EXPECT_GT(stats.capped, 0u) << "the test should exercise the cap";
        RecordProperty("capped_fraction_g" + std::to_string(g), std::to_string(stats.capped_fraction()));
    }
}

TEST(Furnace, AbsorbingMediumNeverAboveOne) {
    SphereBoundary sphere(kCentre, 1.0);
    WalkSettings settings;
    for (double omega : {0.5, 0.9, 0.999}) {
        MediumCoefficients m = isotropic(omega, 10.0);
        m.g = 0.7;
        Estimate e = estimate_albedo(m, settings, sphere, Incidence::Diffuse, 20000, 8);
        for (int c = 0; c < 3; ++c) {
            EXPECT_LE(e.max_sample[c], 1.0) << "omega=" << omega;
            EXPECT_LT(e.mean[c], 1.0) << "omega=" << omega;
        }
    }
}

TEST(Furnace, ChromaticExtinctionMeanIsOnePerChannel) {
    SphereBoundary sphere(kCentre, 1.0);
    WalkSettings settings;
    settings.max_bounces = 1 << 16;
    MediumCoefficients m;
    m.sigma_t = glm::dvec3(2.0, 8.0, 30.0);  // strongly chromatic: the MIS has work to do
    m.albedo = glm::dvec3(1.0);
    m.g = 0.5;
    Estimate e = estimate_albedo(m, settings, sphere, Incidence::Diffuse, 100000, 9);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(e.mean[c] + e.lost()[c], 1.0, 3.0 * e.se[c]) << "channel " << c;
        EXPECT_LT(e.se[c], 0.01);
    }
}
