#include "accumulation/wind.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::accumulation {

WindField::WindField(const WindSettings& s, uint64_t seed)
    : enabled_(s.enabled && s.speed > 0),
      dir_(glm::length(s.direction) > 0 ? glm::vec2(glm::normalize(s.direction)) : glm::vec2(1, 0)),
      speed_(float(s.speed)),
      gust_(float(s.gust)),
      inv_scale_(float(1.0 / s.gust_scale)),
      inv_period_(float(1.0 / s.gust_period)),
      noise_(seed ^ 0x77696E64ull) {}

glm::vec3 WindField::velocity(float x, float y, float z, float t) const {
    if (!enabled_) return glm::vec3(0.0f);
    glm::vec2 v = dir_ * speed_;
    if (gust_ > 0) {
        // Frozen-turbulence advection: sample the noise in the frame moving with the wind.
        const float ax = (x - dir_.x * speed_ * t) * inv_scale_;
        const float az = (z - dir_.y * speed_ * t) * inv_scale_;
        const float at = t * inv_period_ + y * inv_scale_ * 0.5f;
        const float along = noise_.fbm(ax, az, at, 2);
        const float across = noise_.fbm(ax + 31.7f, az - 17.3f, at + 5.1f, 2);
        v += dir_ * (speed_ * gust_ * 2.0f * along);
        v += glm::vec2(-dir_.y, dir_.x) * (speed_ * gust_ * across);
    }
    return glm::vec3(v.x, 0.0f, v.y);
}

WindLattice::WindLattice(const WindField& wind, float t, glm::vec3 lo, glm::vec3 hi)
    : gusty_(wind.gusty()), mean_(wind.mean()), lo_(lo) {
    if (!gusty_) return;
    // A quarter of the gust size, coarsened if the box would need > 2^18 nodes.
    float h = 0.25f * wind.gust_scale();
    const glm::vec3 ext = glm::max(hi - lo, glm::vec3(1e-3f));
    while ((ext.x / h + 2) * (ext.y / h + 2) * (ext.z / h + 2) > float(1 << 18)) h *= 1.25f;
    nx_ = int(std::ceil(ext.x / h)) + 1;
    ny_ = int(std::ceil(ext.y / h)) + 1;
    nz_ = int(std::ceil(ext.z / h)) + 1;
    inv_h_ = glm::vec3(1.0f / h);
    v_.resize(size_t(nx_) * size_t(ny_) * size_t(nz_));
    tbb::parallel_for(tbb::blocked_range<int>(0, nz_), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k)
            for (int j = 0; j < ny_; ++j)
                for (int i = 0; i < nx_; ++i) {
                    const glm::vec3 w = wind.velocity(lo.x + i * h, lo.y + j * h, lo.z + k * h, t);
                    v_[(size_t(k) * size_t(ny_) + size_t(j)) * size_t(nx_) + size_t(i)] = glm::vec2(w.x, w.z);
                }
    });
}

glm::vec3 WindLattice::at(glm::vec3 p) const {
    if (!gusty_) return glm::vec3(mean_.x, 0.0f, mean_.y);
    const glm::vec3 f = (p - lo_) * inv_h_;
    const float fx = std::clamp(f.x, 0.0f, float(nx_ - 1));
    const float fy = std::clamp(f.y, 0.0f, float(ny_ - 1));
    const float fz = std::clamp(f.z, 0.0f, float(nz_ - 1));
    const int i = std::min(int(fx), nx_ - 2 < 0 ? 0 : nx_ - 2);
    const int j = std::min(int(fy), ny_ - 2 < 0 ? 0 : ny_ - 2);
    const int k = std::min(int(fz), nz_ - 2 < 0 ? 0 : nz_ - 2);
    const float tx = fx - i, ty = fy - j, tz = fz - k;
    const size_t sx = nx_ > 1 ? 1 : 0, sy = ny_ > 1 ? size_t(nx_) : 0, sz = nz_ > 1 ? size_t(nx_) * size_t(ny_) : 0;
    const size_t b = (size_t(k) * size_t(ny_) + size_t(j)) * size_t(nx_) + size_t(i);
    auto lerp = [](glm::vec2 a, glm::vec2 c, float u) { return a + (c - a) * u; };
    const glm::vec2 c00 = lerp(v_[b], v_[b + sx], tx), c10 = lerp(v_[b + sy], v_[b + sy + sx], tx);
    const glm::vec2 c01 = lerp(v_[b + sz], v_[b + sz + sx], tx), c11 = lerp(v_[b + sz + sy], v_[b + sz + sy + sx], tx);
    const glm::vec2 v = lerp(lerp(c00, c10, ty), lerp(c01, c11, ty), tz);
    return glm::vec3(v.x, 0.0f, v.y);
}

}  // namespace snowfx::plugin::accumulation
