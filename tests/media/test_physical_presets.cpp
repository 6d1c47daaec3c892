// Physical presets: the walk's measured diffuse albedo per channel matches the
// closed form exp(-4 sqrt((1-w)/(3(1-g)))) (docs/snow-optics.md §2.5) within 2e-3.
// Sample counts come from the standard error needed: a walk returns ~0 or
// ~1, so var ~ a(1-a); N = a(1-a) / se^2 with se = 6e-4 puts 2e-3 at 3.3 se.
// Snow barely absorbs (1-w ~ 1e-7 in blue), so walks are long: the cap is
// raised to 2^20 and the energy still lost there is measured and allowed
// for on the side where it acts.
#include "walk_estimators.h"
#include "media/analytic_boundary.h"

#include <gtest/gtest.h>
#include <algorithm>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {
void check_preset(const std::string& name, uint64_t seed) {
    HalfSpaceBoundary half;
    WalkSettings settings;
    settings.max_bounces = 1 << 20;
    MediumCoefficients m = physical_coefficients(snow_preset(name));
    double darkest = diffuse_albedo_closed_form(std::min({m.albedo.x, m.albedo.y, m.albedo.z}), m.g);
    const double se_goal = 6e-4;
    int n = int(darkest * (1.0 - darkest) / (se_goal * se_goal));
    Estimate e = estimate_albedo(m, settings, half, Incidence::Diffuse, n, seed);
    for (int c = 0; c < 3; ++c) {
        double closed = diffuse_albedo_closed_form(m.albedo[c], m.g);
        EXPECT_GE(closed, e.mean[c] - 2e-3) << name << " channel " << c << " measured " << e.mean[c];
        EXPECT_LE(closed, e.mean[c] + e.lost()[c] + 2e-3) << name << " channel " << c << " measured " << e.mean[c];
        EXPECT_LT(e.se[c], 1.2 * se_goal) << name << ": too few samples for a 2e-3 test";
        EXPECT_LT(e.lost()[c], 1e-3) << name << ": cap loss too large";
    }
    ::testing::Test::RecordProperty(name + "_walks", std::to_string(n));
    ::testing::Test::RecordProperty(name + "_mean_bounces", std::to_string(e.stats.mean_bounces()));
}
}  // namespace

TEST(PhysicalPresets, FreshMeasuredDiffuseAlbedoMatchesClosedForm) { check_preset("fresh", 17); }
TEST(PhysicalPresets, RoundedMeasuredDiffuseAlbedoMatchesClosedForm) { check_preset("rounded", 18); }
TEST(PhysicalPresets, CoarseMeasuredDiffuseAlbedoMatchesClosedForm) { check_preset("coarse", 19); }
TEST(PhysicalPresets, PackedMeasuredDiffuseAlbedoMatchesClosedForm) { check_preset("packed", 20); }
