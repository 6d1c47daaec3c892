// Film output: multi-channel float EXR (beauty as R,G,B; other layers as
// "<layer>.<channel>") and an 8-bit PNG through the OCIO view. Both written
// to a temporary file beside the target, checked, fsync'ed, then renamed
// (io/output_file.h): a full disk throws OutputError, never leaves a short file.
#include "color/ocio.h"
#include "io/image_output.h"
#include "render/api.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <stdexcept>

namespace snowfx::render {
namespace {

void write_image(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc src_type, const void* data) {
    io::write_image_atomic(path, spec, src_type, data);  // OutputError (exit 4) on any failure
}

}  // namespace

void write_exr(const Film& film, const std::string& path) {
    std::vector<std::string> names;
    std::vector<const Film::Layer*> layers;
    auto beauty = film.layers.find("beauty");
    if (beauty == film.layers.end()) throw std::runtime_error(path + ": film has no beauty layer");
    // Beauty first (R, G, B), then the other layers.
    layers.push_back(&beauty->second);
    for (auto& c : beauty->second.channels) names.push_back(c);
    for (auto& [name, l] : film.layers) {
        if (name == "beauty") continue;
        layers.push_back(&l);
        for (auto& c : l.channels) names.push_back(name + "." + c);
    }
    const int nc = int(names.size());
    const size_t np = size_t(film.width) * film.height;
    std::vector<float> px(np * nc);
    int off = 0;
    for (const Film::Layer* l : layers) {
        const int lc = int(l->channels.size());
        if (l->data.size() != np * lc) throw std::runtime_error(path + ": film layer size mismatch");
        for (size_t i = 0; i < np; ++i)
            for (int c = 0; c < lc; ++c) px[i * nc + off + c] = l->data[i * lc + c];
        off += lc;
    }
    OIIO::ImageSpec spec(film.width, film.height, nc, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.attribute("compression", "zip");
    for (auto& [k, v] : film.metadata) spec.attribute(k, v);
    spec.attribute("snowfx:partial", film.partial ? "1" : "0");
    write_image(path, spec, OIIO::TypeDesc::FLOAT, px.data());
}

void write_png(const Film& film, const std::string& path, const std::string& view, double exposure) {
    auto it = film.layers.find("beauty");
    if (it == film.layers.end()) throw std::runtime_error(path + ": film has no beauty layer");
    std::vector<float> rgb = it->second.data;
    const float k = float(std::exp2(exposure));
    for (float& v : rgb) v = std::isfinite(v) ? v * k : 0.0f;
    color::apply_view(rgb.data(), rgb.size() / 3, view);
    std::vector<uint8_t> px(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i)
        px[i] = uint8_t(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f));
    OIIO::ImageSpec spec(film.width, film.height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    write_image(path, spec, OIIO::TypeDesc::UINT8, px.data());
}

}  // namespace snowfx::render
