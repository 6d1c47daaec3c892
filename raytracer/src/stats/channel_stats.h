// Per-channel statistics of the selected pixels of an estimate image.
//
// The standard error of the image mean comes from the variance of each pixel's
// estimate that the renderer stored: pixels are independent estimates, so
//     Var(mean) = sum_i Var(m_i) / P^2.
// The spread of pixel values (std_dev) mixes image structure with noise and
// is reported, but it is not the standard error. Without variance channels the
// standard error is left out (NaN) rather than guessed.
#pragma once

#include "stats/exr_image.h"

#include <cstdint>
#include <vector>

namespace snowfx::stats {

struct ChannelStats {
    std::string name;
    uint64_t pixels = 0;         // selected pixels with a finite value
    uint64_t nan_count = 0, inf_count = 0;  // selected pixels excluded from the sums
    double mean = 0;
    double std_dev = 0;          // spread of pixel values (unbiased), 0 for one pixel
    double std_error = 0;        // of the mean, from the stored variance; NaN without variance
    double min = 0, max = 0;
    uint64_t zero_variance = 0;  // finite pixels whose stored variance is 0
};

// One entry per channel of `est`; `selected` has width*height entries (0/1).
std::vector<ChannelStats> channel_stats(const EstimateImage& est, const std::vector<unsigned char>& selected);

}  // namespace snowfx::stats
