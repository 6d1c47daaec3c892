// Latitude-longitude radiance map over the sphere with importance sampling
// by a marginal/conditional CDF of luminance·sin θ. Texels are piecewise
// constant, so lookup and pdf are exactly consistent.
// Mapping (Y up): θ = acos(y) ∈ [0, π] is the row (v = θ/π, row 0 = zenith),
// φ = atan2(x, z) ∈ [0, 2π) the column (u = φ/2π); `rotation` turns the map
// about +Y.
#pragma once

#include "render/distribution.h"
#include "render/texture.h"

#include <memory>

namespace snowfx::render {

class EnvironmentMap {
public:
    EnvironmentMap(Image img, float rotation, bool importance_sampling);
    glm::vec3 radiance(const glm::vec3& dir) const;
    // Direction with density *pdf (solid angle).
    glm::vec3 sample(glm::vec2 u, float* pdf, glm::vec3* radiance) const;
    float pdf(const glm::vec3& dir) const;

private:
    glm::vec2 to_uv(const glm::vec3& d) const;
    glm::vec3 from_uv(glm::vec2 uv) const;
    Image img_;
    float rotation_;
    bool importance_;
    std::unique_ptr<Distribution2D> dist_;
};

}  // namespace snowfx::render
