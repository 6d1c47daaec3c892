// Synthetic "renders" with known statistics: every pixel's samples are drawn
// from mu(x,y,c) * Gamma(k, 1/k) (mean mu, relative per-sample std dev
// 1/sqrt(k): skewed and positive like path-traced radiance), and the image
// stores what a renderer stores: the sample mean and its variance.
#pragma once

#include "stats/exr_image.h"
#include "snowfx/common/rng.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

namespace synthetic {

// splitmix64: a tiny seedable generator, one per pixel (order-independent).
using SplitMix = snowfx::common::SplitMix64;

enum class Layout { kVarianceOfMean, kSampleVariance, kSumSq, kNoVariance };

struct Spec {
    int width = 64, height = 64, spp = 16;
    double rel_sd = 0.5;  // per-sample std dev / mean
    uint64_t seed = 1;
    std::function<double(int x, int y, int c)> mu = [](int, int, int c) { return 0.3 + 0.2 * c; };
    Layout layout = Layout::kVarianceOfMean;
};

inline snowfx::stats::ExrImage make(const Spec& s) {
    using snowfx::stats::ExrImage;
    ExrImage img;
    img.width = s.width;
    img.height = s.height;
    const size_t n = img.pixel_count();
    const char* names[3] = {"R", "G", "B"};
    std::vector<std::vector<float>> mean(3, std::vector<float>(n)), var(3, std::vector<float>(n)),
        sumsq(3, std::vector<float>(n));
    const double k = 1.0 / (s.rel_sd * s.rel_sd);
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const size_t i = size_t(y) * s.width + x;
            // Hash (seed, pixel) into the start state: plain offsets would make
            // neighbouring pixels' streams overlap.
            SplitMix h1{s.seed};
            SplitMix h2{h1() ^ (i * 0xd1b54a32d192ed03ull)};
            SplitMix rng{h2()};
            std::gamma_distribution<double> gamma(k, 1.0 / k);
            for (int c = 0; c < 3; ++c) {
                const double mu = s.mu(x, y, c);
                double sum = 0, sq = 0;
                for (int j = 0; j < s.spp; ++j) {
                    const double v = mu * gamma(rng);
                    sum += v;
                    sq += v * v;
                }
                const double m = sum / s.spp;
                const double s2 = s.spp > 1 ? std::max(0.0, (sq - s.spp * m * m) / (s.spp - 1)) : 0.0;
                mean[c][i] = float(m);
                var[c][i] = float(s.layout == Layout::kSampleVariance ? s2 : s2 / s.spp);
                sumsq[c][i] = float(sq);
            }
        }
    for (int c = 0; c < 3; ++c) {
        img.channel_names.push_back(names[c]);
        img.channels.push_back(mean[c]);
    }
    if (s.layout == Layout::kVarianceOfMean || s.layout == Layout::kSampleVariance)
        for (int c = 0; c < 3; ++c) {
            img.channel_names.push_back(std::string("variance.") + names[c]);
            img.channels.push_back(var[c]);
        }
    if (s.layout == Layout::kSumSq)
        for (int c = 0; c < 3; ++c) {
            img.channel_names.push_back(std::string("sumsq.") + names[c]);
            img.channels.push_back(sumsq[c]);
        }
    if (s.layout == Layout::kSampleVariance || s.layout == Layout::kSumSq) {
        img.channel_names.push_back("spp");
        img.channels.push_back(std::vector<float>(n, float(s.spp)));
    }
    if (s.layout == Layout::kSampleVariance) img.attributes["snowfx:variance"] = "sample";
    return img;
}

inline std::string tmp_path(const std::string& name) { return std::string(SNOWFX_TEST_TMP) + "/" + name; }

}  // namespace synthetic
