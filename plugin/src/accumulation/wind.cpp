#include "accumulation/wind.h"

#include <cmath>

namespace snowfx::accumulation {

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

}  // namespace snowfx::accumulation
