#include "stats/selection.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace snowfx::stats {

Region parse_region(const std::string& text) {
    std::istringstream in(text);
    int v[4];
    char comma;
    for (int i = 0; i < 4; ++i) {
        if (!(in >> v[i]) || (i < 3 && !(in >> comma && comma == ',')))
            throw std::invalid_argument("--region '" + text + "': expected x0,y0,x1,y1 (integers)");
    }
    if (in >> comma) throw std::invalid_argument("--region '" + text + "': expected exactly 4 numbers");
    Region r{v[0], v[1], v[2], v[3]};
    if (r.x0 < 0 || r.y0 < 0 || r.x1 <= r.x0 || r.y1 <= r.y0)
        throw std::invalid_argument("--region '" + text + "': need 0 <= x0 < x1 and 0 <= y0 < y1 (x1,y1 exclusive)");
    return r;
}

MaskSpec parse_mask(const std::string& text) {
    MaskSpec m;
    const size_t eq = text.find('=');
    m.aov = text.substr(0, eq);
    if (m.aov.empty()) throw std::invalid_argument("--mask '" + text + "': expected AOV or AOV=ID");
    if (eq != std::string::npos) {
        const std::string id = text.substr(eq + 1);
        size_t used = 0;
        try {
            m.id = std::stoll(id, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (id.empty() || used != id.size())
            throw std::invalid_argument("--mask '" + text + "': ID must be an integer");
    }
    return m;
}

namespace {

const std::vector<float>* find_aov(const ExrImage& img, const std::string& aov) {
    if (auto* c = img.channel(aov)) return c;
    for (size_t i = 0; i < img.channel_names.size(); ++i)
        if (img.channel_names[i].rfind(aov + ".", 0) == 0) return &img.channels[i];
    return nullptr;
}

}  // namespace

std::vector<unsigned char> select_pixels(const ExrImage& img, const std::optional<Region>& region,
                                         const std::optional<MaskSpec>& mask) {
    std::vector<unsigned char> sel(img.pixel_count(), 1);
    if (region) {
        const Region& r = *region;
        if (r.x1 > img.width || r.y1 > img.height)
            throw ImageError(img.path + ": region " + std::to_string(r.x0) + "," + std::to_string(r.y0) + "," +
                             std::to_string(r.x1) + "," + std::to_string(r.y1) + " is outside the " +
                             std::to_string(img.width) + "x" + std::to_string(img.height) + " image");
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1) sel[size_t(y) * img.width + x] = 0;
    }
    if (mask) {
        const std::vector<float>* aov = find_aov(img, mask->aov);
        if (!aov) throw ImageError(img.path + ": no mask AOV '" + mask->aov + "'");
        for (size_t i = 0; i < sel.size(); ++i) {
            const float v = (*aov)[i];
            const bool in = mask->id ? (std::isfinite(v) && std::llround(v) == *mask->id) : v > 0.5f;
            if (!in) sel[i] = 0;
        }
    }
    return sel;
}

}  // namespace snowfx::stats
