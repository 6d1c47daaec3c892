// Comparing a test render against a reference, both with per-pixel means and
// variances of those means (Mitsuba 3's image test, Welch form):
//
//   per pixel and channel   z = (m_t - m_r) / sqrt(v_t + v_r)
//                           p = erfc(|z| / sqrt 2)        (two-sided)
//       or, when the variances are estimates with few degrees of freedom
//       (a snowfx render's replicas - 1), Student's t with the Welch–
//       Satterthwaite degrees of freedom;
//   rejected when p < alpha_pixel, the Sidak-corrected level over the N tests,
//       alpha_pixel = 1 - (1 - alpha)^(1/N);
//   the pixel test passes when the accepted fraction of pixels reaches
//   `min_accept_fraction` (Mitsuba: 99.75 %; low-spp variance estimates are
//   noisy, so a strict "no rejection" would fail on heavy tails).
//   Zero variance in both: equal means accept, different means reject.
//   Each pixel's variance is first kept above the other image's scaled to
//   its sample count when the other has more samples (see floor_variance in
//   compare.cpp: a few samples that agree by chance estimate a variance of 0).
//
// Plus mean tests, where small biases show: the whole selection and a grid of
// regions, per channel, t = (mean_t - mean_r) / se, with se² = Σ d_i² / P² from
// the pixels' differences d_i themselves (unbiased under "no change", however
// the files' variances were estimated), a normal test, Sidak-corrected
// together at level alpha. A NaN/Inf pixel in either image rejects.
#pragma once

#include "stats/exr_image.h"

#include <cstdint>
#include <string>
#include <vector>

namespace snowfx::stats {

struct CompareOptions {
    double alpha = 0.01;
    double min_accept_fraction = 0.9975;
    int region_grid = 4;  // regions: the image cut into grid x grid rectangles; 0 = none
};

struct PixelTest {
    uint64_t pixels = 0;        // selected pixels tested
    uint64_t accepted = 0;
    uint64_t non_finite = 0;    // pixels with a NaN/Inf mean or variance in either image
    uint64_t zero_variance = 0; // pixels where both variances are 0 in some channel
    double alpha_pixel = 0;     // Sidak-corrected level per (pixel, channel)
    double z_critical = 0;      // |z| above this rejects
    double accepted_fraction = 0;
    bool pass = false;
};

struct MeanTest {
    std::string where;          // "image" or "region x0,y0,x1,y1"
    std::string channel;
    uint64_t pixels = 0;
    double test_mean = 0, ref_mean = 0;
    double std_error = 0;       // of the difference
    double z = 0, p_value = 1;
    bool pass = true;
};

struct CompareResult {
    int width = 0, height = 0;
    PixelTest pixel_test;
    std::vector<MeanTest> mean_tests;
    double alpha_mean = 0;      // Sidak-corrected level per mean test
    std::vector<float> abs_z;   // per pixel, max over channels; inf: rejected outright; NaN: not tested
    std::vector<unsigned char> non_finite;  // per pixel: a NaN/Inf in either image
    bool pass = false;
};

// Both images need variance. `selected`: 0/1 per pixel. Throws ImageError on
// mismatched sizes/channels or missing variance.
CompareResult compare(const EstimateImage& test, const EstimateImage& reference,
                      const std::vector<unsigned char>& selected, const CompareOptions& options);

// Sidak: per-test level giving family-wise level alpha over n tests.
double sidak_alpha(double alpha, uint64_t n);
// Two-sided p-value of a standard normal z, and of Student's t with `dof`
// degrees of freedom (infinite: the normal).
double two_sided_p(double z);
double two_sided_p(double t, double dof);
// Welch–Satterthwaite degrees of freedom of the variance estimate v1 + v2.
double welch_dof(double v1, double dof1, double v2, double dof2);

// 8-bit PNG heat map of |z|: grey up to the critical value, red above, blue
// for pixels not tested, magenta for NaN/Inf. Throws ImageError.
void write_heatmap(const CompareResult& result, const std::string& png_path);

}  // namespace snowfx::stats
