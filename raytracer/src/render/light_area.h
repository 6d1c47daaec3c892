// Area light of an emissive static mesh: uniform radiance `emission` from
// the front side (the side of the winding/vertex normal) of every triangle;
// sampled by area (triangle chosen by area, uniform inside).
#pragma once

#include "render/distribution.h"
#include "render/embree_scene.h"
#include "render/light.h"

namespace snowfx::render {

class AreaLight : public Light {
public:
    AreaLight(const RenderObject& object, glm::vec3 emission);
    bool sample(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const override;
    // Solid-angle pdf of sample() producing the point `hit` seen from ref_p.
    float pdf_hit(const glm::vec3& ref_p, const SurfaceHit& hit) const;
    float area() const { return area_; }
    // Lambertian emitter, one side: π L A.
    float power(float) const override;

private:
    const RenderObject& obj_;
    glm::vec3 emission_;
    std::unique_ptr<Distribution1D> dist_;
    float area_ = 0;
};

}  // namespace snowfx::render
