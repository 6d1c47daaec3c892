#include "stats/exr_image.h"

#include "io/image_output.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>

namespace snowfx::stats {

const std::vector<float>* ExrImage::channel(const std::string& name) const {
    for (size_t i = 0; i < channel_names.size(); ++i)
        if (channel_names[i] == name) return &channels[i];
    return nullptr;
}

ExrImage read_exr(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string err = OIIO::geterror();
        throw ImageError(path + ": cannot open image" + (err.empty() ? "" : ": " + err));
    }
    ExrImage img;
    img.path = path;
    // Multi-part EXRs: every part of the first part's size contributes channels.
    for (int sub = 0; in->seek_subimage(sub, 0); ++sub) {
        const OIIO::ImageSpec& spec = in->spec();
        if (sub == 0) {
            img.width = spec.width;
            img.height = spec.height;
            for (const auto& p : spec.extra_attribs)
                if (p.type() == OIIO::TypeString) img.attributes[p.name().string()] = p.get_string(1 << 16);
        } else if (spec.width != img.width || spec.height != img.height) {
            continue;
        }
        const size_t n = img.pixel_count();
        const int nc = spec.nchannels;
        std::vector<float> interleaved(n * nc);
        if (!in->read_image(sub, 0, 0, nc, OIIO::TypeDesc::FLOAT, interleaved.data()))
            throw ImageError(path + ": cannot read pixels (truncated or corrupt?): " + in->geterror());
        for (int c = 0; c < nc; ++c) {
            std::vector<float> plane(n);
            for (size_t i = 0; i < n; ++i) plane[i] = interleaved[i * nc + c];
            img.channel_names.push_back(spec.channel_name(c));
            img.channels.push_back(std::move(plane));
        }
    }
    if (img.channels.empty()) throw ImageError(path + ": image has no channels");
    return img;
}

void write_exr(const ExrImage& image, const std::string& path) {
    const int nc = static_cast<int>(image.channels.size());
    OIIO::ImageSpec spec(image.width, image.height, nc, OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channel_names;
    spec.alpha_channel = -1;
    for (const auto& [k, v] : image.attributes) spec.attribute(k, v);
    const size_t n = image.pixel_count();
    std::vector<float> interleaved(n * nc);
    for (int c = 0; c < nc; ++c)
        for (size_t i = 0; i < n; ++i) interleaved[i * nc + c] = image.channels[c][i];

    try {
        io::write_image_atomic(path, spec, OIIO::TypeDesc::FLOAT, interleaved.data(), "openexr");
    } catch (const std::exception& e) {
        throw ImageError(e.what());
    }
}

namespace {

const std::vector<float>* find_first(const ExrImage& img, std::initializer_list<std::string> names) {
    for (const auto& n : names)
        if (auto* c = img.channel(n)) return c;
    return nullptr;
}

}  // namespace

EstimateImage estimates(const ExrImage& img, const std::vector<std::string>& channel_names) {
    EstimateImage est;
    est.width = img.width;
    est.height = img.height;
    const size_t n = img.pixel_count();
    const std::vector<float>* spp = find_first(img, {"spp", "spp.count", "spp.Y", "spp.N", "samples", "N"});
    auto attr = img.attributes.find("snowfx:variance");
    const bool per_sample = attr != img.attributes.end() && attr->second == "sample";
    if (per_sample && !spp)
        throw ImageError(img.path + ": header says snowfx:variance=sample but there is no 'spp' channel");

    std::string source;
    for (size_t k = 0; k < channel_names.size(); ++k) {
        const std::string& c = channel_names[k];
        const std::vector<float>* mean = find_first(img, {c, "beauty." + c});
        if (!mean) {
            std::string have;
            for (const auto& h : img.channel_names) have += (have.empty() ? "" : ",") + h;
            throw ImageError(img.path + ": no channel '" + c + "' (channels: " + have + ")");
        }
        ChannelEstimate ce;
        ce.name = c;
        ce.mean = *mean;
        std::string this_source;
        if (const auto* var = find_first(img, {"variance." + c, c + ".variance"})) {
            ce.var_of_mean = *var;
            this_source = "variance";
            if (per_sample) {
                for (size_t i = 0; i < n; ++i)
                    ce.var_of_mean[i] = (*spp)[i] > 0 ? (*var)[i] / (*spp)[i] : 0.0f;
                this_source = "variance/spp";
            }
        } else if (const auto* sumsq = find_first(img, {"sumsq." + c, c + ".sumsq"}); sumsq && spp) {
            // Unbiased sample variance of the samples, then of their mean.
            ce.var_of_mean.resize(n);
            for (size_t i = 0; i < n; ++i) {
                const double N = (*spp)[i], m = (*mean)[i];
                double v = N > 1 ? ((*sumsq)[i] / N - m * m) * N / (N - 1) / N : 0.0;
                ce.var_of_mean[i] = static_cast<float>(v > 0 ? v : 0);
            }
            this_source = "sumsq";
        }
        // Either every channel has variance or none does: a half-described
        // image would mix two kinds of standard error in one report.
        if (k == 0) source = this_source;
        else if (this_source != source)
            throw ImageError(img.path + ": channel '" + c + "' has variance '" + this_source +
                             "' but '" + channel_names[0] + "' has '" + source + "'");
        for (float& v : ce.var_of_mean)
            if (!(v >= 0)) v = std::isnan(v) ? v : 0.0f;  // negative round-off -> 0; NaN stays (reported)
        est.channels.push_back(std::move(ce));
    }
    est.variance_source = source;
    if (spp) est.samples = *spp;
    if (auto r = img.attributes.find("snowfx:replicas"); r != img.attributes.end() && source == "variance") {
        // One replica (a 1-spp render) has no spread: its variance is 0 and stays a plain z-test.
        const double replicas = std::atof(r->second.c_str());
        if (replicas >= 2) est.variance_dof = replicas - 1;
    }
    return est;
}

}  // namespace snowfx::stats
