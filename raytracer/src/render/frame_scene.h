// Everything one frame renders with: materials and lights created from the
// scene through the registries, area lights for emissive meshes, and the
// Embree geometry.
#pragma once

#include "render/embree_scene.h"
#include "render/light.h"
#include "render/light_area.h"
#include "render/material.h"
#include "render/texture.h"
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
    std::unique_ptr<RenderGeometry> geometry;
    TextureCache textures;
};

// Throws std::runtime_error naming the material / light / object on bad input.
std::unique_ptr<FrameScene> build_frame_scene(const Scene& scene, const FrameGeometry& geometry);

}  // namespace snowfx::render
