#include "render/frame_scene.h"

#include "render/material_registry.h"
#include "scene/param_reader.h"

#include <filesystem>
#include <stdexcept>

namespace snowfx::render {

std::unique_ptr<FrameScene> build_frame_scene(const Scene& scene, const FrameGeometry& geometry) {
    auto fs = std::make_unique<FrameScene>();
    const std::string dir = std::filesystem::path(scene.path).parent_path().string();

    const MaterialType* diffuse = find_material_type("diffuse");
    MaterialContext dctx{"default", dir, &fs->textures};
    fs->materials.push_back(diffuse->create(default_params(diffuse->params), dctx));
    fs->material_names.push_back("");
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const MaterialDesc& m = scene.materials[i];
        const MaterialType* t = find_material_type(m.type);
        const std::string where = scene.path + ": /materials/" + std::to_string(i);
        if (!t) throw std::runtime_error(where + "/type: unknown material type '" + m.type + "'");
        try {
            fs->materials.push_back(t->create(m.params, MaterialContext{m.name, dir, &fs->textures}));
        } catch (const std::exception& e) {
            throw std::runtime_error(where + ": " + e.what());
        }
        fs->material_names.push_back(m.name);
    }
    auto material_of = [&](const std::string& name, const std::string& object) {
        if (name.empty()) return 0;
        for (size_t i = 1; i < fs->material_names.size(); ++i)
            if (fs->material_names[i] == name) return int(i);
        throw std::runtime_error("object '" + object + "': unknown material '" + name + "'");
    };
    auto has_subsurface = [&](int m) { return fs->materials[m]->subsurface() != nullptr; };
    fs->geometry = std::make_unique<RenderGeometry>(geometry, material_of, has_subsurface);

    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const LightDesc& l = scene.lights[i];
        const std::string where = scene.path + ": /lights/" + std::to_string(i);
        const LightType* t = find_light_type(l.type);
        if (!t) throw std::runtime_error(where + "/type: unknown light type '" + l.type + "'");
        try {
            fs->lights.push_back(t->create(l.params, LightContext{&scene.lights, dir, "/lights/" + std::to_string(i)}));
        } catch (const std::exception& e) {
            throw std::runtime_error(where + ": " + e.what());
        }
    }
    const auto& objects = fs->geometry->objects();
    fs->object_area_light.assign(objects.size(), nullptr);
    for (size_t o = 0; o < objects.size(); ++o) {
        if (objects[o].kind != RenderObject::Kind::Mesh) continue;
        const glm::vec3 e = fs->materials[objects[o].material]->emission();
        if (!(e.x > 0 || e.y > 0 || e.z > 0)) continue;
        auto al = std::make_unique<AreaLight>(objects[o], e);
        fs->object_area_light[o] = al.get();
        fs->lights.push_back(std::move(al));
    }
    for (auto& l : fs->lights)
        if (l->is_infinite()) fs->infinite_lights.push_back(l.get());
    return fs;
}

}  // namespace snowfx::render
