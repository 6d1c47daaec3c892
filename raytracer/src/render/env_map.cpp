#include "render/env_map.h"

#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace snowfx::render {

namespace {

// IEEE half <-> float for finite values in [0, 1] (what the scaled map
// holds), in integer arithmetic so that flush-to-zero / denormals-are-zero
// modes of the render threads cannot touch small values. Round to nearest even.
uint16_t half_from_unit(float v) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    const int e = int(b >> 23) - 127 + 15;  // the half's biased exponent
    if (e < -10) return 0;
    const uint32_t m = (b & 0x7FFFFFu) | 0x800000u;  // 24-bit significand
    // Normal: drop 13 bits (the exponent field follows from e); subnormal: more.
    const int shift = e >= 1 ? 13 : 14 - e;
    uint32_t h = m >> shift;
    const uint32_t rest = m & ((1u << shift) - 1), halfway = 1u << (shift - 1);
    if (e >= 1) h = (uint32_t(e) << 10) | (h & 0x3FFu);
    if (rest > halfway || (rest == halfway && (h & 1))) ++h;  // a carry into the exponent is right
    return uint16_t(h);
}

float half_to_float(uint32_t h) {
    if (h < 0x400u) return float(h) * 0x1p-24f;  // zero and subnormals
    const uint32_t b = (h << 13) + (112u << 23);
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}

}  // namespace

EnvironmentMap::EnvironmentMap(Image img, float rotation, bool importance_sampling, int sampling_block, Storage storage,
                               Mapping mapping)
    : width_(img.width), height_(img.height), block_(sampling_block), mapping_(mapping), rotation_(rotation),
      importance_(importance_sampling) {
    const int w = width_, h = height_, b = sampling_block;
    if (b < 1 || w % b || h % b) throw std::invalid_argument("environment map: sampling block must divide its size");
    const int bw = w / b, bh = h / b;
    column_block_.resize(size_t(w));
    row_block_.resize(size_t(h));
    for (int x = 0; x < w; ++x) column_block_[size_t(x)] = x / b;
    for (int y = 0; y < h; ++y) row_block_[size_t(y)] = (y / b) * bw;
    // Texel solid angle ∝ sin θ of its row (lat-long), the same for all (equal area).
    auto row_weight = [&](int y) { return mapping == Mapping::EqualArea ? 1.0 : std::sin(kPi * (y + 0.5) / h); };
    double lum = 0, weight = 0;
    float max_value = 0;
    for (int y = 0; y < h; ++y) {
        const double s = row_weight(y);
        for (int x = 0; x < w; ++x) {
            lum += s * std::max(0.0f, luminance(img.texel(x, y)));
            weight += s;
            max_value = std::max(max_value, max_component(img.texel(x, y)));
        }
    }
    mean_luminance_ = weight > 0 ? float(lum / weight) : 0.0f;
    // Density ∝ max component · the texel's solid angle, per block.
    if (importance_) {
        std::vector<float> f(size_t(bw) * bh, 0.0f);
        for (int y = 0; y < h; ++y) {
            const float s = float(row_weight(y));
            for (int x = 0; x < w; ++x)
                f[size_t(y / b) * bw + x / b] += std::max(0.0f, max_component(img.texel(x, y))) * s / float(b * b);
        }
        dist_ = std::make_unique<Distribution2D>(f, bw, bh);
    }
    if (storage == Storage::Half) {
        half_scale_ = max_value > 0 ? max_value : 1.0f;
        half_texels_.resize(size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec3 L = glm::max(img.texel(x, y), glm::vec3(0)) / half_scale_;
                half_texels_[size_t(y) * w + x] = uint64_t(half_from_unit(L.x)) | uint64_t(half_from_unit(L.y)) << 16 |
                                                  uint64_t(half_from_unit(L.z)) << 32;
            }
        block_pdf_.assign(size_t(bw) * bh, 0.0f);
        if (importance_)
            for (int y = 0; y < bh; ++y)
                for (int x = 0; x < bw; ++x) block_pdf_[size_t(y) * bw + x] = dist_->bin_pdf(x, y);
        return;
    }
    texels_.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            texels_[size_t(y) * w + x] = {img.texel(x, y), importance_ ? dist_->bin_pdf(x / b, y / b) : 0.0f};
}

inline glm::vec2 EnvironmentMap::to_uv(const glm::vec3& d) const {
    constexpr float kInv2Pi = 1 / (2 * kPi);  // multiplications: divisions cost ~4x on every lookup
    float phi = fast::atan2(d.x, d.z) - rotation_;
    phi = phi - 2 * kPi * std::floor(phi * kInv2Pi);
    float v;
    if (mapping_ == Mapping::EqualArea) {
        v = 0.5f * (1 - d.y);
    } else {
        // θ = acos(y) as atan2(sin θ, cos θ): no libm call, and accurate near the poles.
        v = fast::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y) * (1 / kPi);
    }
    return {std::clamp(phi * kInv2Pi, 0.0f, 0x1.fffffep-1f), std::clamp(v, 0.0f, 0x1.fffffep-1f)};
}

inline EnvironmentMap::TexelRef EnvironmentMap::texel_at(glm::vec2 uv) const {
    const int x = std::min(int(uv.x * float(width_)), width_ - 1);
    const int y = std::min(int(uv.y * float(height_)), height_ - 1);
    return {y * width_ + x, row_block_[size_t(y)] + column_block_[size_t(x)]};
}

inline glm::vec3 EnvironmentMap::texel_radiance(TexelRef t) const {
    if (half_texels_.empty()) return texels_[size_t(t.index)].L;
    const uint64_t h = half_texels_[size_t(t.index)];
    return half_scale_ * glm::vec3(half_to_float(uint32_t(h) & 0xFFFFu), half_to_float(uint32_t(h >> 16) & 0xFFFFu),
                                   half_to_float(uint32_t(h >> 32) & 0xFFFFu));
}

inline float EnvironmentMap::texel_pdf(TexelRef t) const {
    if (half_texels_.empty()) return texels_[size_t(t.index)].pdf;
    return block_pdf_[size_t(t.block)];
}

// sin θ of a unit direction as √(x² + z²): √(1 - y²) cancels near the poles
// (relative error ~1e-3 in the first row), and the pdf of an escaped ray must
// match the one its sample was drawn with.
static float sin_theta(const glm::vec3& d) { return std::sqrt(d.x * d.x + d.z * d.z); }

// Solid-angle density: dω = 2π² sin θ du dv (lat-long), 4π du dv (equal area).
inline float EnvironmentMap::pdf_uv(float bin_pdf, const glm::vec3& d) const {
    if (!importance_) return 1 / (4 * kPi);
    if (mapping_ == Mapping::EqualArea) return bin_pdf * (1 / (4 * kPi));
    const float s = sin_theta(d);
    return s > 0 ? bin_pdf / (2 * kPi * kPi * s) : 0;
}

glm::vec3 EnvironmentMap::radiance(const glm::vec3& dir) const { return texel_radiance(texel_at(to_uv(dir))); }

float EnvironmentMap::pdf(const glm::vec3& dir) const { return pdf_uv(texel_pdf(texel_at(to_uv(dir))), dir); }

glm::vec3 EnvironmentMap::radiance_pdf(const glm::vec3& dir, float* pdf) const {
    const TexelRef t = texel_at(to_uv(dir));
    *pdf = pdf_uv(texel_pdf(t), dir);
    return texel_radiance(t);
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
    if (mapping_ == Mapping::EqualArea) {
        c = 1 - 2 * uv.y;
        s = std::sqrt(std::max(0.0f, 1 - c * c));
        *pdf = map_pdf * (1 / (4 * kPi));
    } else {
        fast::sincos(kPi * uv.y, &s, &c);
        *pdf = s > 0 ? map_pdf / (2 * kPi * kPi * s) : 0;
    }
    fast::sincos(phi, &sp, &cp);
    *L = texel_radiance(texel_at(uv));
    return {s * sp, c, s * cp};
}

}  // namespace snowfx::render
