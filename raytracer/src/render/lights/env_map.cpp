#include "render/lights/env_map.h"
#include "snowfx/common/constants.h"

#include "render/sampling/sampling.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {

EnvironmentMap::EnvironmentMap(Image img, float rotation, bool importance_sampling)
    : width_(img.width), height_(img.height), rotation_(rotation), importance_(importance_sampling) {
    const int w = width_, h = height_;
    // Texel solid angle ∝ sin θ of its row.
    auto row_weight = [&](int y) { return std::sin(kPi * (y + 0.5) / h); };
    double lum = 0, weight = 0;
    for (int y = 0; y < h; ++y) {
        const double s = row_weight(y);
        for (int x = 0; x < w; ++x) {
            lum += s * std::max(0.0f, luminance(img.texel(x, y)));
            weight += s;
        }
    }
    mean_luminance_ = weight > 0 ? float(lum / weight) : 0.0f;
    // Density ∝ the largest max component of the texel and its eight
    // neighbours (columns wrap, rows clamp) · the texel's solid angle: the
    // interpolated radiance reaches half a texel into a black neighbour, and
    // the density must not be 0 where it is not.
    if (importance_) {
        std::vector<float> m(size_t(w) * h), f(size_t(w) * h, 0.0f);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) m[size_t(y) * w + x] = std::max(0.0f, max_component(img.texel(x, y)));
        for (int y = 0; y < h; ++y) {
            const float s = float(row_weight(y));
            for (int x = 0; x < w; ++x) {
                float v = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int yy = std::clamp(y + dy, 0, h - 1), xx = (x + dx + w) % w;
                        v = std::max(v, m[size_t(yy) * w + xx]);
                    }
                f[size_t(y) * w + x] = v * s;
            }
        }
        dist_ = std::make_unique<Distribution2D>(f, w, h);
    }
    texels_.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            texels_[size_t(y) * w + x] = {img.texel(x, y), importance_ ? dist_->bin_pdf(x, y) : 0.0f};
}

inline glm::vec2 EnvironmentMap::to_uv(const glm::vec3& d) const {
    // Multiplies by 1/(2 pi): divisions cost ~4x on every lookup.
    float phi = fast::atan2(d.x, d.z) - rotation_;
    phi = phi - 2 * kPi * std::floor(phi * common::kInv2PiF);
    // θ = acos(y) as atan2(sin θ, cos θ): no libm call, and accurate near the poles.
    const float v = fast::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y) * (1 / kPi);
    return {std::clamp(phi * common::kInv2PiF, 0.0f, 0x1.fffffep-1f), std::clamp(v, 0.0f, 0x1.fffffep-1f)};
}

inline const EnvironmentMap::Texel& EnvironmentMap::texel_at(glm::vec2 uv) const {
    const int x = std::min(int(uv.x * float(width_)), width_ - 1);
    const int y = std::min(int(uv.y * float(height_)), height_ - 1);
    return texels_[size_t(y) * width_ + x];
}

// Texel (x, y)'s centre is at ((x + 1/2) / w, (y + 1/2) / h): the corners
// around uv are int(u w + 1/2) - 1 and int(u w + 1/2) (u w + 1/2 > 0),
// columns wrapping (φ is periodic), rows clamped at the poles.
inline glm::vec3 EnvironmentMap::radiance_at(glm::vec2 uv) const {
    const float xh = uv.x * float(width_) + 0.5f, yh = uv.y * float(height_) + 0.5f;
    const int ip = std::clamp(int(xh), 0, width_), jp = int(yh);  // the clamp keeps NaN inside
    const float tx = std::min(1.0f, std::max(0.0f, xh - float(ip))), ty = std::min(1.0f, std::max(0.0f, yh - float(jp)));
    const int x0 = ip == 0 ? width_ - 1 : ip - 1, x1 = ip == width_ ? 0 : ip;
    const int y0 = std::clamp(jp, 1, height_) - 1, y1 = std::clamp(jp, 0, height_ - 1);
    const Texel* r0 = &texels_[size_t(y0) * width_];
    const Texel* r1 = &texels_[size_t(y1) * width_];
    const float sx = 1 - tx, sy = 1 - ty;
    return sy * (sx * r0[x0].L + tx * r0[x1].L) + ty * (sx * r1[x0].L + tx * r1[x1].L);
}

// sin θ of a unit direction as √(x² + z²): √(1 - y²) cancels near the poles
// (relative error ~1e-3 in the first row), and the pdf of an escaped ray must
// match the one its sample was drawn with.
static float sin_theta(const glm::vec3& d) { return std::sqrt(d.x * d.x + d.z * d.z); }

// Solid-angle density: dω = 2π² sin θ du dv.
inline float EnvironmentMap::pdf_uv(float bin_pdf, const glm::vec3& d) const {
    if (!importance_) return 1 / (4 * kPi);
    const float s = sin_theta(d);
    return s > 0 ? bin_pdf / (2 * kPi * kPi * s) : 0;
}

glm::vec3 EnvironmentMap::radiance(const glm::vec3& dir) const { return radiance_at(to_uv(dir)); }

float EnvironmentMap::pdf(const glm::vec3& dir) const { return pdf_uv(texel_at(to_uv(dir)).pdf, dir); }

glm::vec3 EnvironmentMap::radiance_pdf(const glm::vec3& dir, float* pdf) const {
    const glm::vec2 uv = to_uv(dir);
    *pdf = pdf_uv(texel_at(uv).pdf, dir);
    return radiance_at(uv);
}

glm::vec3 EnvironmentMap::sample(glm::vec2 u, float* pdf, glm::vec3* L) const {
    if (!importance_) {
        *pdf = 1 / (4 * kPi);
        const glm::vec3 d = sample_uniform_sphere(u);
        *L = radiance(d);
        return d;
    }
    float map_pdf;
    const glm::vec2 uv = dist_->sample(u, &map_pdf);
    const float phi = 2 * kPi * uv.x + rotation_;
    float s, c, sp, cp;
    fast::sincos(kPi * uv.y, &s, &c);
    *pdf = s > 0 ? map_pdf / (2 * kPi * kPi * s) : 0;
    fast::sincos(phi, &sp, &cp);
    *L = radiance_at(uv);
    return {s * sp, c, s * cp};
}

}  // namespace snowfx::render
