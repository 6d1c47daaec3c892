// The reference comparison: Sidak levels, zero-variance pixels, NaN pixels,
// the false-positive rate of self-comparisons over seeds, detection of a 2 %
// brightness change in a region, the heat map.
#include "binomial.h"
#include "stats/compare.h"
#include "stats/selection.h"
#include "synthetic.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::stats;

namespace {
std::vector<unsigned char> all(const EstimateImage& e) {
    return std::vector<unsigned char>(size_t(e.width) * e.height, 1);
}
EstimateImage est(const synthetic::Spec& s) { return estimates(synthetic::make(s), {"R", "G", "B"}); }
}  // namespace

TEST(Compare, SidakLevelGivesFamilyWiseAlpha) {
    EXPECT_DOUBLE_EQ(sidak_alpha(0.01, 1), 0.01);
    for (uint64_t n : {10ull, 4096ull, 3000000ull}) {
        const double a = sidak_alpha(0.01, n);
        EXPECT_NEAR(1 - std::pow(1 - a, double(n)), 0.01, 1e-9) << n;
        EXPECT_LT(a, 0.01 / n * 1.01);
    }
    EXPECT_NEAR(two_sided_p(1.959963985), 0.05, 1e-9);
    EXPECT_DOUBLE_EQ(two_sided_p(0), 1.0);
}

TEST(Compare, ZeroVariancePixelsNeverDivideByZero) {
    // Both images: black background (zero variance) on the left half.
    synthetic::Spec a;
    a.width = a.height = 32;
    a.mu = [](int x, int, int) { return x < 16 ? 0.0 : 0.5; };
    synthetic::Spec b = a;
    b.seed = 2;
    CompareResult r = compare(est(a), est(b), all(est(a)), {});
    EXPECT_EQ(r.pixel_test.zero_variance, 16u * 32u);
    EXPECT_EQ(r.pixel_test.non_finite, 0u);
    for (size_t i = 0; i < r.abs_z.size(); ++i) ASSERT_FALSE(std::isnan(r.abs_z[i])) << i;
    EXPECT_EQ(r.abs_z[0], 0.0f);  // equal zero-variance means: z = 0, accepted
    EXPECT_TRUE(r.pass);

    // Zero variance with different means: rejected with |z| = inf, not NaN.
    synthetic::Spec c = a;
    c.mu = [](int x, int y, int) { return x < 16 ? (x == 3 && y == 5 ? 0.25 : 0.0) : 0.5; };
    c.rel_sd = 1e-30;  // constant samples: zero variance everywhere
    synthetic::Spec d = c;
    d.mu = a.mu;
    d.seed = 3;
    CompareResult r2 = compare(est(c), est(d), all(est(c)), {});
    const size_t i = 5 * 32 + 3;
    EXPECT_TRUE(std::isinf(r2.abs_z[i]));
    EXPECT_EQ(r2.pixel_test.accepted, r2.pixel_test.pixels - 1);
    EXPECT_EQ(r2.pixel_test.non_finite, 0u);
    for (const auto& m : r2.mean_tests) EXPECT_FALSE(std::isnan(m.z)) << m.where;
}

TEST(Compare, SingleNaNPixelFailsAndIsReported) {
    synthetic::Spec a, b;
    b.seed = 99;
    ExrImage img = synthetic::make(a);
    img.channels[0][10 * 64 + 20] = std::nanf("");
    EstimateImage t = estimates(img, {"R", "G", "B"});
    CompareResult r = compare(t, est(b), all(t), {});
    EXPECT_EQ(r.pixel_test.non_finite, 1u);
    EXPECT_EQ(r.pixel_test.accepted, r.pixel_test.pixels - 1);
    EXPECT_TRUE(r.non_finite[10 * 64 + 20]);
    EXPECT_FALSE(r.pass) << "a NaN pixel must fail the comparison";
    bool image_mean_failed = false;
    for (const auto& m : r.mean_tests)
        if (m.where == "image" && m.channel == "R") image_mean_failed = !m.pass;
    EXPECT_TRUE(image_mean_failed);
}

// Self-comparisons at other seeds: the number of failing runs must be
// consistent with alpha (binomial bound at the 0.1 % level). The family is
// the pixel test plus the mean tests, each at alpha, so the rate is <= 2 alpha.
static int self_comparison_failures(int runs, double alpha, int spp, int size) {
    int failures = 0;
    for (int s = 0; s < runs; ++s) {
        synthetic::Spec a, b;
        a.width = a.height = b.width = b.height = size;
        a.spp = b.spp = spp;
        a.rel_sd = b.rel_sd = 1.0;  // exponential-like samples: heavy tails at 16 spp
        a.mu = b.mu = [](int x, int y, int c) { return (x / 8 + y / 8) % 2 ? 0.8 - 0.1 * c : 0.2 + 0.05 * c; };
        a.seed = 10 + 2 * s;
        b.seed = 11 + 2 * s;
        CompareOptions o;
        o.alpha = alpha;
        failures += compare(est(a), est(b), all(est(a)), o).pass ? 0 : 1;
    }
    return failures;
}

TEST(Compare, FalsePositiveRateOver20Seeds) {
    const int runs = 20;
    const double alpha = 0.01;
    const int failures = self_comparison_failures(runs, alpha, 16, 64);
    const int bound = binomial::failure_bound(runs, 2 * alpha, 1e-3);
    std::printf("self-comparison at 16 spp: %d/%d runs failed at alpha %.2f (bound %d)\n", failures, runs, alpha,
                bound);
    EXPECT_LT(failures, bound);
}

TEST(Compare, FalsePositiveRateOver200SeedsAtAlpha5Percent) {
    // A looser alpha makes the rate measurable: it must not exceed 2 alpha
    // beyond binomial noise (and must not be 0 when alpha-level tests run:
    // that would mean the test is insensitive, i.e. the variances are wrong).
    const int runs = 200;
    const double alpha = 0.05;
    const int failures = self_comparison_failures(runs, alpha, 16, 32);
    std::printf("self-comparison at 16 spp: %d/%d runs failed at alpha %.2f\n", failures, runs, alpha);
    EXPECT_LT(failures, binomial::failure_bound(runs, 2 * alpha, 1e-3));
    // At least the mean tests run at level alpha: seeing fewer than this many
    // failures at a true rate alpha has probability < 0.1 %.
    int lower = 0;
    while (1 - binomial::upper_tail(runs, alpha, lower + 1) < 1e-3) ++lower;
    EXPECT_GE(failures, lower);
}

TEST(Compare, TwoPercentBrightnessChangeInARegionIsDetected) {
    // 128x128 at 16 spp, per-sample relative sd 0.5; the test image is 2 %
    // brighter in the 64x64 top-left region (one cell of a 2x2 grid).
    synthetic::Spec ref, same, brighter;
    ref.width = ref.height = same.width = same.height = brighter.width = brighter.height = 128;
    ref.seed = 5;
    same.seed = 6;
    brighter.seed = 6;
    brighter.mu = [base = ref.mu](int x, int y, int c) { return base(x, y, c) * (x < 64 && y < 64 ? 1.02 : 1.0); };
    CompareOptions o;
    o.region_grid = 2;
    // The power is known from the truth: a region mean mu differs by 0.02 mu
    // with se sqrt(2 * (0.5 mu)^2 / 16 / 4096) (any mu): z = 7.2, far beyond
    // the Sidak critical value (~3.4 for 15 tests).
    const double expected_z = 0.02 / std::sqrt(2 * std::pow(0.5, 2) / 16 / 4096);
    ASSERT_GT(expected_z, 6.0);

    CompareResult r0 = compare(est(same), est(ref), all(est(ref)), o);
    EXPECT_TRUE(r0.pass) << "no change must pass";
    CompareResult r = compare(est(brighter), est(ref), all(est(ref)), o);
    EXPECT_FALSE(r.pass) << "a 2 % brighter region must fail";
    EXPECT_TRUE(r.pixel_test.pass) << "per pixel, 2 % is far inside the 16-spp noise";
    bool region_failed = false, other_region_failed = false;
    for (const auto& m : r.mean_tests) {
        if (m.where == "region 0,0,64,64" && !m.pass) {
            region_failed = true;
            EXPECT_NEAR(m.z, expected_z, 4.0) << m.channel;  // z ~ N(expected, 1)
        }
        if (m.where.rfind("region", 0) == 0 && m.where != "region 0,0,64,64" && !m.pass) other_region_failed = true;
    }
    EXPECT_TRUE(region_failed);
    EXPECT_FALSE(other_region_failed) << "the change must be located in its region";
}

TEST(Compare, RegionSelectionRestrictsTheTest) {
    synthetic::Spec ref, brighter;
    ref.width = ref.height = brighter.width = brighter.height = 128;
    brighter.seed = 8;
    brighter.mu = [base = ref.mu](int x, int y, int c) { return base(x, y, c) * (x < 64 && y < 64 ? 1.05 : 1.0); };
    EstimateImage t = est(brighter), r = est(ref);
    ExrImage shape;
    shape.width = shape.height = 128;
    auto right_half = select_pixels(shape, parse_region("64,0,128,128"), std::nullopt);
    EXPECT_TRUE(compare(t, r, right_half, {}).pass);
    auto left_top = select_pixels(shape, parse_region("0,0,64,64"), std::nullopt);
    EXPECT_FALSE(compare(t, r, left_top, {}).pass);
}

TEST(Compare, IncompatibleImagesAreErrors) {
    synthetic::Spec a, b;
    b.width = 32;
    EXPECT_THROW(compare(est(a), est(b), all(est(a)), {}), ImageError);
    synthetic::Spec c;
    c.layout = synthetic::Layout::kNoVariance;
    EXPECT_THROW(compare(est(a), est(c), all(est(a)), {}), ImageError);
}

TEST(Compare, HeatMapMarksRejectedPixels) {
    synthetic::Spec a, b;
    b.seed = 4;
    b.mu = [base = a.mu](int x, int y, int c) { return base(x, y, c) * (x == 7 && y == 9 ? 3.0 : 1.0); };
    CompareResult r = compare(est(b), est(a), all(est(a)), {});
    EXPECT_GT(r.abs_z[9 * 64 + 7], r.pixel_test.z_critical);
    const std::string path = synthetic::tmp_path("heatmap.png");
    write_heatmap(r, path);
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().width, 64);
    std::vector<unsigned char> px(64 * 64 * 3);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
    const unsigned char* hot = &px[(9 * 64 + 7) * 3];
    EXPECT_EQ(hot[0], 255);
    EXPECT_EQ(hot[2], 0);
    const unsigned char* cold = &px[(30 * 64 + 30) * 3];
    EXPECT_EQ(cold[0], cold[2]) << "accepted pixels are grey";
}

TEST(Compare, StudentTAndWelchDegreesOfFreedom) {
    // Two-sided 5 % points of Student's t (tables): 12.706 (1), 2.365 (7), 2.042 (30).
    EXPECT_NEAR(two_sided_p(12.7062, 1), 0.05, 1e-5);
    EXPECT_NEAR(two_sided_p(2.36462, 7), 0.05, 1e-5);
    EXPECT_NEAR(two_sided_p(2.04227, 30), 0.05, 1e-5);
    EXPECT_DOUBLE_EQ(two_sided_p(1.5, std::numeric_limits<double>::infinity()), two_sided_p(1.5));
    // Welch-Satterthwaite: equal variances and dof add; a known variance (inf dof) keeps the other's.
    EXPECT_NEAR(welch_dof(1, 7, 1, 7), 14, 1e-12);
    EXPECT_NEAR(welch_dof(2, 7, 0, 7), 7, 1e-12);
    EXPECT_NEAR(welch_dof(1, 7, 1, std::numeric_limits<double>::infinity()), 28, 1e-12);
}

TEST(Compare, PixelsWhoseFewSamplesAgreeTakeTheReferencesScaledVariance) {
    // A 16-spp pixel whose samples all agree stores variance 0; the reference
    // at 256 spp knows the pixel varies. Without the floor the tiny difference
    // of means would be "infinitely significant".
    synthetic::Spec ref;
    ref.width = ref.height = 16;
    ref.spp = 256;
    ExrImage t = synthetic::make(ref), r = synthetic::make(ref);
    const size_t i = 5 * 16 + 7;
    for (size_t c = 0; c < 3; ++c) {
        const double v_per_sample = t.channels[3 + c][i] * 256;  // variance.C of the mean x 256
        t.channels[c][i] = float(r.channels[c][i] + 0.5 * std::sqrt(v_per_sample / 16));  // half a 16-spp SE off
        t.channels[3 + c][i] = 0;  // the 16 samples agreed
    }
    ASSERT_EQ(t.channel_names[3], "variance.R");
    t.channel_names.push_back("spp");
    t.channels.push_back(std::vector<float>(t.pixel_count(), 16.0f));
    r.channel_names.push_back("spp");
    r.channels.push_back(std::vector<float>(r.pixel_count(), 256.0f));
    const EstimateImage et = estimates(t, {"R", "G", "B"}), er = estimates(r, {"R", "G", "B"});
    const CompareResult res = compare(et, er, all(et), {});
    EXPECT_LT(res.abs_z[i], 1.0f);  // |d| / sqrt(v_ref 256/16 + v_ref): ~0.5
    EXPECT_EQ(res.pixel_test.accepted, res.pixel_test.pixels);
}

TEST(Compare, MeanTestsUseThePixelDifferencesNotTheStoredVariance) {
    // Variance channels 9x too large (an upper bound, as renders without
    // replicas store) must not blunt the mean tests: a 2 % change of the whole
    // image that is 6 true standard errors is found, and no change passes.
    synthetic::Spec a, b, c;
    a.seed = 1;
    b.seed = 2;
    c.seed = 2;
    c.mu = [base = a.mu](int x, int y, int ch) { return base(x, y, ch) * 1.02; };
    auto inflated = [](const synthetic::Spec& s) {
        EstimateImage e = est(s);
        for (auto& ch : e.channels)
            for (float& v : ch.var_of_mean) v *= 9;
        return e;
    };
    // True se of the image mean difference: sqrt(2 (0.5 mu)^2 / 16 / 4096) = 0.0028 mu: 2 % is z ~ 7.
    CompareOptions o;
    o.region_grid = 0;
    EXPECT_TRUE(compare(inflated(b), inflated(a), all(est(a)), o).pass);
    const CompareResult r = compare(inflated(c), inflated(a), all(est(a)), o);
    bool image_failed = false;
    for (const auto& m : r.mean_tests) image_failed |= m.where == "image" && !m.pass && m.z > 4;
    EXPECT_TRUE(image_failed) << "the stored-variance test would see z ~ 2.4 only";
}
