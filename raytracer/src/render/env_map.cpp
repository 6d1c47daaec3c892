#include "render/env_map.h"

#include "render/sampling.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {

EnvironmentMap::EnvironmentMap(Image img, float rotation, bool importance_sampling)
    : img_(std::move(img)), rotation_(rotation), importance_(importance_sampling) {
    if (!importance_) return;
    const int w = img_.width, h = img_.height;
    std::vector<float> f(size_t(w) * h);
    for (int y = 0; y < h; ++y) {
        const float s = std::sin(kPi * (y + 0.5f) / h);
        for (int x = 0; x < w; ++x) f[size_t(y) * w + x] = std::max(0.0f, max_component(img_.texel(x, y))) * s;
    }
    dist_ = std::make_unique<Distribution2D>(f, w, h);
}

glm::vec2 EnvironmentMap::to_uv(const glm::vec3& d) const {
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float phi = std::atan2(d.x, d.z) - rotation_;
    phi = phi - 2 * kPi * std::floor(phi / (2 * kPi));
    return {std::min(phi / (2 * kPi), 0x1.fffffep-1f), std::min(theta / kPi, 0x1.fffffep-1f)};
}

glm::vec3 EnvironmentMap::from_uv(glm::vec2 uv) const {
    const float theta = kPi * uv.y, phi = 2 * kPi * uv.x + rotation_;
    const float s = std::sin(theta);
    return {s * std::sin(phi), std::cos(theta), s * std::cos(phi)};
}

glm::vec3 EnvironmentMap::radiance(const glm::vec3& dir) const {
    const glm::vec2 uv = to_uv(dir);
    const int x = std::min(int(uv.x * img_.width), img_.width - 1);
    const int y = std::min(int(uv.y * img_.height), img_.height - 1);
    return img_.texel(x, y);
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
    const float s = std::sin(kPi * uv.y);
    *pdf = s > 0 ? map_pdf / (2 * kPi * kPi * s) : 0;
    const int x = std::min(int(uv.x * img_.width), img_.width - 1);
    const int y = std::min(int(uv.y * img_.height), img_.height - 1);
    *L = img_.texel(x, y);
    return from_uv(uv);
}

float EnvironmentMap::pdf(const glm::vec3& dir) const {
    if (!importance_) return 1 / (4 * kPi);
    const glm::vec2 uv = to_uv(dir);
    const float s = std::sin(kPi * uv.y);
    return s > 0 ? dist_->pdf(uv) / (2 * kPi * kPi * s) : 0;
}

}  // namespace snowfx::render
