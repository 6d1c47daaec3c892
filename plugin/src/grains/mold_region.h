// The snow mold's level set (mold/mold.h Sdf: narrow band, unnormalised
// gradient) seen as a HostSdf, so grains can be seeded inside it or collide
// with it like any host.
#pragma once

#include "grains/host_collision.h"
#include "mold/mold.h"

#include <memory>

namespace snowfx::grains {

class MoldRegion final : public HostSdf {
public:
    explicit MoldRegion(std::shared_ptr<const plugin::mold::Sdf> sdf) : sdf_(std::move(sdf)) {}
    float distance(const glm::vec3& p) const override { return sdf_->distance(p); }
    glm::vec3 normal(const glm::vec3& p) const override {
        const glm::vec3 g = sdf_->gradient(p);
        const float len = glm::length(g);
        return len > 0 ? g / len : glm::vec3(0.0f);
    }
private:
    std::shared_ptr<const plugin::mold::Sdf> sdf_;
};

}  // namespace snowfx::grains
