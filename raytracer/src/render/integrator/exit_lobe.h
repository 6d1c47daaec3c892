// The lobe a path leaves a subsurface walk's exit with when the material
// names none (SubsurfaceExit::exit_lobe is null; subsurface.h, step 4):
// Lambertian transmission into the outer hemisphere, albedo 1, in the exit's
// local frame (z = outward normal). One definition for both integrators, the
// wavefront (integrator.cpp) and the reference (reference_path.cpp).
#pragma once

#include "render/materials/material.h"

namespace snowfx::render {

class LambertianExit : public Material {
public:
    glm::vec3 eval(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override;
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override;
    // wi cosine-distributed: weight f cos / pdf = 1.
    bool sample(const SurfaceHit&, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const override;
    glm::vec3 albedo(const SurfaceHit&) const override { return glm::vec3(1); }
};

// The instance both integrators use.
extern const LambertianExit kLambertianExit;

}  // namespace snowfx::render
