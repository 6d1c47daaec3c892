#include "render/env_map.h"

#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace snowfx::render {

EnvironmentMap::EnvironmentMap(Image img, float rotation, bool importance_sampling, int sampling_block)
    : width_(img.width), height_(img.height), rotation_(rotation), importance_(importance_sampling) {
    const int w = width_, h = height_, b = sampling_block;
    if (b < 1 || w % b || h % b) throw std::invalid_argument("environment map: sampling block must divide its size");
    texels_.resize(size_t(w) * h);
    double lum = 0, weight = 0;
    for (int y = 0; y < h; ++y) {
        const double s = std::sin(kPi * (y + 0.5) / h);  // texel solid angle ∝ sin θ
        for (int x = 0; x < w; ++x) {
            texels_[size_t(y) * w + x] = {img.texel(x, y), 0.0f};
            lum += s * std::max(0.0f, luminance(img.texel(x, y)));
            weight += s;
        }
    }
    mean_luminance_ = weight > 0 ? float(lum / weight) : 0.0f;
    if (!importance_) return;
    // Density ∝ max component · sin θ (the solid angle of a texel row), per block.
    const int bw = w / b, bh = h / b;
    std::vector<float> f(size_t(bw) * bh, 0.0f);
    for (int y = 0; y < h; ++y) {
        const float s = std::sin(kPi * (y + 0.5f) / h);
        for (int x = 0; x < w; ++x)
            f[size_t(y / b) * bw + x / b] += std::max(0.0f, max_component(img.texel(x, y))) * s / float(b * b);
    }
    dist_ = std::make_unique<Distribution2D>(f, bw, bh);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) texels_[size_t(y) * w + x].pdf = dist_->bin_pdf(x / b, y / b);
}

glm::vec2 EnvironmentMap::to_uv(const glm::vec3& d) const {
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float phi = std::atan2(d.x, d.z) - rotation_;
    phi = phi - 2 * kPi * std::floor(phi / (2 * kPi));
    return {std::min(phi / (2 * kPi), 0x1.fffffep-1f), std::min(theta / kPi, 0x1.fffffep-1f)};
}

const EnvironmentMap::Texel& EnvironmentMap::texel(glm::vec2 uv) const {
    const int x = std::min(int(uv.x * width_), width_ - 1);
    const int y = std::min(int(uv.y * height_), height_ - 1);
    return texels_[size_t(y) * width_ + x];
}

// Solid-angle density: dω = 2π² sin θ du dv.
float EnvironmentMap::pdf_uv(float bin_pdf, float sin_theta) const {
    if (!importance_) return 1 / (4 * kPi);
    return sin_theta > 0 ? bin_pdf / (2 * kPi * kPi * sin_theta) : 0;
}

glm::vec3 EnvironmentMap::radiance(const glm::vec3& dir) const { return texel(to_uv(dir)).L; }

float EnvironmentMap::pdf(const glm::vec3& dir) const {
    return pdf_uv(texel(to_uv(dir)).pdf, safe_sqrt(1 - dir.y * dir.y));
}

glm::vec3 EnvironmentMap::radiance_pdf(const glm::vec3& dir, float* pdf) const {
    const Texel& t = texel(to_uv(dir));
    *pdf = pdf_uv(t.pdf, safe_sqrt(1 - dir.y * dir.y));
    return t.L;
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
    const float theta = kPi * uv.y, phi = 2 * kPi * uv.x + rotation_;
    const float s = std::sin(theta);
    *pdf = s > 0 ? map_pdf / (2 * kPi * kPi * s) : 0;
    *L = texel(uv).L;
    return {s * std::sin(phi), std::cos(theta), s * std::cos(phi)};
}

}  // namespace snowfx::render
