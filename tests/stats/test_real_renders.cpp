// The statistics on real renders of tests/data/farm_turntable.json (frame 1,
// 64x48): 20 renders at 16 spp with other seeds against a 256-spp reference
// must fail no more often than alpha allows; a region made 2 % brighter must
// be detected. Renders are made with the built snowfx and kept in the test's
// scratch folder while they are newer than the executable.
#include "binomial.h"
#include "stats/compare.h"
#include "stats/exr_image.h"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using namespace snowfx::stats;

namespace {

const int kWidth = 64, kHeight = 48;

std::string render(int spp, int seed) {
    const std::string scene = std::string(SNOWFX_TEST_DATA) + "/farm_turntable.json";
    const std::string base = std::string(SNOWFX_TEST_TMP) + "/real_" + std::to_string(spp) + "spp_seed" +
                             std::to_string(seed);
    const std::string out = base + "_0001.exr";  // frame 1 of the pattern below
    std::error_code ec;
    if (fs::exists(out) && fs::last_write_time(out, ec) > fs::last_write_time(SNOWFX_BIN, ec)) return out;
    const std::string cmd = std::string("'") + SNOWFX_BIN + "' render '" + scene + "' --frames 1 --spp " +
                            std::to_string(spp) + " --seed " + std::to_string(seed) + " -D render/width=" +
                            std::to_string(kWidth) + " -D render/height=" + std::to_string(kHeight) +
                            " --progress none -o '" + base + "_####.exr' > '" + base + ".log' 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << "render failed: " << cmd << " (see " << base << ".log)";
    return out;
}

EstimateImage load(const std::string& path) { return estimates(read_exr(path), {"R", "G", "B"}); }

std::vector<unsigned char> all() { return std::vector<unsigned char>(size_t(kWidth) * kHeight, 1); }

}  // namespace

TEST(RealRenders, FalsePositiveRateOver20Seeds) {
    const EstimateImage ref = load(render(256, 1000));
    const int runs = 20;
    const double alpha = 0.01;
    int failures = 0, pixel_failures = 0, mean_failures = 0;
    double worst_fraction = 1;
    for (int s = 1; s <= runs; ++s) {
        CompareResult r = compare(load(render(16, s)), ref, all(), {});
        failures += r.pass ? 0 : 1;
        pixel_failures += r.pixel_test.pass ? 0 : 1;
        bool means_ok = true;
        for (const auto& m : r.mean_tests) means_ok &= m.pass;
        mean_failures += means_ok ? 0 : 1;
        worst_fraction = std::min(worst_fraction, r.pixel_test.accepted_fraction);
    }
    std::printf("real renders, 16 spp vs 256 spp, %d seeds at alpha %.2f: %d failed (pixel test %d, mean tests %d); "
                "lowest accepted pixel fraction %.4f\n",
                runs, alpha, failures, pixel_failures, mean_failures, worst_fraction);
    // Each run is two families at level alpha: rate <= 2 alpha. More failures
    // than this bound happen with probability < 0.1 % when the test is right.
    EXPECT_LT(failures, binomial::failure_bound(runs, 2 * alpha, 1e-3));
}

namespace {

// `img` with every channel of the pixels in [x0,x1)x[y0,y1) scaled by k
// (means by k, variances by k^2: the same render of a brighter scene).
EstimateImage brighter(EstimateImage img, int x0, int y0, int x1, int y1, double k) {
    for (auto& c : img.channels)
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t i = size_t(y) * img.width + x;
                c.mean[i] = float(c.mean[i] * k);
                c.var_of_mean[i] = float(c.var_of_mean[i] * k * k);
            }
    return img;
}

}  // namespace

TEST(RealRenders, TwoPercentBrighterRegionIsDetected) {
    const EstimateImage ref = load(render(256, 1000));
    const EstimateImage test = load(render(16, 1));
    ASSERT_TRUE(compare(test, ref, all(), {}).pass) << "the unchanged render must pass first";
    // The bottom-left quarter (ground and the box): one cell of a 2x2 grid.
    CompareOptions o;
    o.region_grid = 2;
    CompareResult r = compare(brighter(test, 0, 24, 32, 48, 1.02), ref, all(), o);
    EXPECT_FALSE(r.pass) << "a 2 % brighter quarter was not detected";
    bool located = false;
    for (const auto& m : r.mean_tests) {
        if (m.where == "region 0,24,32,48" && !m.pass) located = true;
        if (m.where.rfind("region", 0) == 0 && m.where != "region 0,24,32,48") {
            EXPECT_TRUE(m.pass) << m.where << " " << m.channel << " z " << m.z;
        }
    }
    EXPECT_TRUE(located);

    // The smallest change the default comparison (4x4 grid) detects in that
    // quarter, for the report: scan 0.25 % steps.
    double smallest = 0;
    for (int step = 1; step <= 40 && smallest == 0; ++step) {
        const double d = 0.0025 * step;
        if (!compare(brighter(test, 0, 24, 32, 48, 1 + d), ref, all(), {}).pass) smallest = d;
    }
    std::printf("smallest brightness change of the bottom-left quarter detected at 16 spp (64x48, default grid): "
                "%.2f %%\n", 100 * smallest);
    EXPECT_GT(smallest, 0);
    EXPECT_LE(smallest, 0.02);
}

TEST(RealRenders, ZeroVariancePixelsOfTheSkyAreHandled) {
    // The sky seen directly is constant: zero variance in both renders.
    CompareResult r = compare(load(render(16, 2)), load(render(16, 3)), all(), {});
    EXPECT_GT(r.pixel_test.zero_variance, 0u);
    EXPECT_EQ(r.pixel_test.non_finite, 0u);
    for (float z : r.abs_z) ASSERT_FALSE(std::isnan(z));
    EXPECT_TRUE(r.pass);
}
