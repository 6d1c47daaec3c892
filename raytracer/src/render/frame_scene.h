// Everything one frame renders with: materials and lights created from the
// scene through the registries, area lights for emissive meshes, and the
// Embree geometry.
#pragma once

#include "render/geometry/embree_scene.h"
#include "render/geometry/particle_lod.h"
#include "render/integrator/snowfall_haze.h"
#include "render/lights/light.h"
#include "render/lights/light_area.h"
#include "render/materials/material.h"
#include "render/materials/texture.h"
#include "scene/scene.h"

#include <memory>
#include <vector>

namespace snowfx::render {

struct FrameScene {
    std::vector<std::unique_ptr<Material>> materials;  // [0] = default grey diffuse
    std::vector<std::string> material_names;
    std::vector<std::unique_ptr<Light>> lights;        // all lights, area lights last
    std::vector<const Light*> infinite_lights;
    std::vector<const AreaLight*> object_area_light;   // per render object (nullptr: none)
    // Next-event estimation picks light i with probability light_pmf[i] ∝ its
    // power (Light::power over the scene's bounding sphere; uniform if no light
    // has any). The MIS weights of escaped rays and emissive hits use the
    // same probabilities, kept per infinite light and per render object.
    std::vector<float> light_pmf;                      // per lights[i]
    std::unique_ptr<Distribution1D> light_selection;   // over light_pmf
    std::vector<float> infinite_light_pmf;             // per infinite_lights[i]
    std::vector<float> object_area_light_pmf;          // per render object (0: none)
    std::unique_ptr<RenderGeometry> geometry;
    TextureCache textures;
    // Particle snowfall as seen from the camera (particle_lod.h): the frame
    // geometry the Embree scene was built from, and the distant snowfall.
    std::unique_ptr<LodFrame> lod;
    std::vector<SnowfallHaze> hazes;
};

// Throws std::runtime_error naming the material / light / object on bad input.
// With `view`, particle media get their level of detail from that camera
// (discs, haze); without, every particle is drawn as its instance.
std::unique_ptr<FrameScene> build_frame_scene(const Scene& scene, const FrameGeometry& geometry,
                                              const ParticleView* view = nullptr);

// (Re)computes the light selection tables of `fs` from per-light weights
// (one per fs.lights entry, >= 0; all zero: uniform).
void set_light_selection(FrameScene& fs, const std::vector<float>& weights);

}  // namespace snowfx::render
