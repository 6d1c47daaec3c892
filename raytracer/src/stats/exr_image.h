// A float image read from an EXR for statistics: every channel, planar, plus
// the string attributes of the header. And, on top of it, the per-pixel
// *estimates* a statistical test needs: the pixel mean and the variance of
// that mean, per colour channel.
//
// Variance channels understood (see docs/image-tests.md), for colour channel C:
//   variance.C          variance of the pixel estimate (of the mean), or the
//                       per-sample variance when the header says
//                       snowfx:variance = "sample" (divided by the spp channel);
//   sumsq.C + spp       sum of squared samples and sample count.
// The sample-count channel is "spp" (or "spp.Y", "samples", "N").
#pragma once

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::stats {

// A file that cannot be read, or lacks a channel: exit code 3 on the command line.
struct ImageError : std::runtime_error { using std::runtime_error::runtime_error; };

struct ExrImage {
    std::string path;
    int width = 0, height = 0;
    std::vector<std::string> channel_names;
    std::vector<std::vector<float>> channels;  // planar, width*height each
    std::map<std::string, std::string> attributes;

    const std::vector<float>* channel(const std::string& name) const;
    size_t pixel_count() const { return static_cast<size_t>(width) * height; }
};

// Reads every channel as float. Throws ImageError naming the file.
ExrImage read_exr(const std::string& path);

// Writes planar float channels to an EXR through a temporary file + rename
// (tests and `snowfx reference`-style tools). Throws ImageError.
void write_exr(const ExrImage& image, const std::string& path);

struct ChannelEstimate {
    std::string name;                 // as asked, e.g. "R"
    std::vector<float> mean;          // per pixel
    std::vector<float> var_of_mean;   // per pixel; empty when the file has no variance
};

struct EstimateImage {
    int width = 0, height = 0;
    std::vector<ChannelEstimate> channels;
    std::string variance_source;      // "variance", "variance/spp", "sumsq", or "" (none)
    // Degrees of freedom of each pixel's variance estimate: replicas - 1 for
    // a snowfx render ("snowfx:replicas"); infinite (a normal z-test) when
    // the file does not say.
    double variance_dof = std::numeric_limits<double>::infinity();
    std::vector<float> samples;       // per pixel sample count; empty when the file has none
    bool has_variance() const { return !variance_source.empty(); }
};

// The estimates of the named channels ("R" is found as "R" or "beauty.R").
// Throws ImageError when a channel is missing.
EstimateImage estimates(const ExrImage& image, const std::vector<std::string>& channel_names);

}  // namespace snowfx::stats
