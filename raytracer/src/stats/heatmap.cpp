// Heat map of a comparison's |z| (see compare.h).
#include "stats/compare.h"

#include "io/image_output.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

namespace snowfx::stats {

void write_heatmap(const CompareResult& res, const std::string& path) {
    const size_t n = static_cast<size_t>(res.width) * res.height;
    std::vector<unsigned char> rgb(n * 3);
    const double zc = res.pixel_test.z_critical;
    for (size_t i = 0; i < n; ++i) {
        const float z = res.abs_z[i];
        unsigned char* p = &rgb[i * 3];
        if (std::isnan(z)) {                 // not tested
            p[0] = 0, p[1] = 0, p[2] = 96;
        } else if (!res.non_finite.empty() && res.non_finite[i]) {  // NaN/Inf in an image
            p[0] = 255, p[1] = 0, p[2] = 255;
        } else if (z > zc) {                 // rejected: red, brighter the further out
            const double t = std::isinf(z) ? 1.0 : std::min(1.0, (z - zc) / zc);
            p[0] = 255, p[1] = static_cast<unsigned char>(200 * t), p[2] = 0;
        } else {                             // accepted: grey ramp up to 60 % at the critical value
            const unsigned char g = static_cast<unsigned char>(std::lround(153.0 * z / zc));
            p[0] = p[1] = p[2] = g;
        }
    }
    OIIO::ImageSpec spec(res.width, res.height, 3, OIIO::TypeDesc::UINT8);
    try {
        io::write_image_atomic(path, spec, OIIO::TypeDesc::UINT8, rgb.data(), "png");
    } catch (const std::exception& e) {
        throw ImageError(e.what());  // "PATH: cannot write: ...", exit 4 in snowfx compare
    }
}

}  // namespace snowfx::stats
