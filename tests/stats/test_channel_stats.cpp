// Per-channel statistics: exact values on a hand-made image, the standard
// error from stored variances against the empirical spread over seeds, and
// NaN/Inf reporting.
#include "stats/channel_stats.h"
#include "synthetic.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::stats;

namespace {
std::vector<unsigned char> all(const ExrImage& img) { return std::vector<unsigned char>(img.pixel_count(), 1); }
}  // namespace

TEST(ChannelStats, ExactOnHandMadeImage) {
    ExrImage img;
    img.width = 3;
    img.height = 2;
    img.channel_names = {"R", "variance.R"};
    img.channels = {{1, 2, 3, 4, 5, 6}, {0.01f, 0.02f, 0.03f, 0.04f, 0.05f, 0.06f}};
    const auto s = channel_stats(estimates(img, {"R"}), all(img));
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].pixels, 6u);
    EXPECT_DOUBLE_EQ(s[0].mean, 3.5);
    EXPECT_NEAR(s[0].std_dev, std::sqrt(17.5 / 5), 1e-12);             // unbiased spread of 1..6
    EXPECT_NEAR(s[0].std_error, std::sqrt(0.21) / 6, 1e-7);            // sqrt(sum var) / P
    EXPECT_EQ(s[0].min, 1);
    EXPECT_EQ(s[0].max, 6);
    EXPECT_EQ(s[0].nan_count, 0u);
}

TEST(ChannelStats, StdErrorFromStoredVarianceMatchesSpreadOverSeeds) {
    // Image means over 200 seeds scatter by the true standard error; the
    // reported std_error (from the per-pixel variance) must agree. The sample
    // std dev of 200 values has relative uncertainty 1/sqrt(2*199) = 5 %:
    // allow 4 sigma. The image has structure (a gradient) so its pixel
    // spread is far larger than the standard error.
    synthetic::Spec spec;
    spec.width = spec.height = 32;
    spec.mu = [](int x, int, int) { return 0.1 + 0.05 * x; };
    const int seeds = 200;
    std::vector<double> means;
    double se_sum = 0, spread = 0;
    for (int s = 0; s < seeds; ++s) {
        spec.seed = 1000 + s;
        ExrImage img = synthetic::make(spec);
        auto st = channel_stats(estimates(img, {"R"}), all(img));
        means.push_back(st[0].mean);
        se_sum += st[0].std_error;
        spread = st[0].std_dev;
    }
    double m = 0, v = 0;
    for (double x : means) m += x;
    m /= seeds;
    for (double x : means) v += (x - m) * (x - m);
    const double empirical = std::sqrt(v / (seeds - 1));
    const double reported = se_sum / seeds;
    EXPECT_NEAR(reported / empirical, 1.0, 4 * (1 / std::sqrt(2.0 * (seeds - 1))))
        << "reported se " << reported << " empirical " << empirical;
    // The true image mean is 0.1 + 0.05 * 15.5 = 0.875.
    EXPECT_NEAR(m, 0.875, 4 * empirical / std::sqrt(seeds));
    EXPECT_GT(spread / std::sqrt(32.0 * 32.0), 3 * reported) << "pixel spread would overstate the error";
}

TEST(ChannelStats, SingleNaNPixelReportedAndExcluded) {
    synthetic::Spec spec;
    ExrImage img = synthetic::make(spec);
    auto before = channel_stats(estimates(img, {"R", "G", "B"}), all(img));
    const size_t bad = 17 * 64 + 5;
    const double bad_value = img.channels[1][bad];
    img.channels[1][bad] = std::nanf("");  // G of one pixel
    img.channels[2][bad + 1] = INFINITY;   // B of the next
    auto s = channel_stats(estimates(img, {"R", "G", "B"}), all(img));
    EXPECT_EQ(s[0].nan_count, 0u);
    EXPECT_EQ(s[1].nan_count, 1u);
    EXPECT_EQ(s[2].inf_count, 1u);
    EXPECT_EQ(s[1].pixels, img.pixel_count() - 1);
    EXPECT_TRUE(std::isfinite(s[1].mean));
    const double P = double(img.pixel_count());
    EXPECT_NEAR(s[1].mean, (before[1].mean * P - bad_value) / (P - 1), 1e-6);
}

TEST(ChannelStats, NoVarianceMeansNoStdError) {
    synthetic::Spec spec;
    spec.layout = synthetic::Layout::kNoVariance;
    ExrImage img = synthetic::make(spec);
    EstimateImage est = estimates(img, {"R"});
    EXPECT_FALSE(est.has_variance());
    auto s = channel_stats(est, all(img));
    EXPECT_TRUE(std::isnan(s[0].std_error));
    EXPECT_TRUE(std::isfinite(s[0].mean));
}

TEST(ChannelStats, ZeroVariancePixelsCounted) {
    synthetic::Spec spec;
    spec.width = spec.height = 8;
    spec.mu = [](int x, int, int) { return x < 4 ? 0.0 : 0.5; };  // left half: black background
    ExrImage img = synthetic::make(spec);
    auto s = channel_stats(estimates(img, {"R"}), all(img));
    EXPECT_EQ(s[0].zero_variance, 32u);
    EXPECT_EQ(s[0].min, 0.0);
    EXPECT_GT(s[0].std_error, 0);
}
