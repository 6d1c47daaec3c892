#include "render/frame_scene.h"

#include "render/materials/material_registry.h"
#include "render/sampling/sampling.h"
#include "scene/param_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace snowfx::render {

std::unique_ptr<FrameScene> build_frame_scene(const Scene& scene, const FrameGeometry& frame_geometry,
                                              const ParticleView* view) {
    auto fs = std::make_unique<FrameScene>();
    const FrameGeometry* lod_input = &frame_geometry;
    if (view && !frame_geometry.media.empty()) {
        fs->lod = std::make_unique<LodFrame>(apply_particle_lod(frame_geometry, *view));
        lod_input = &fs->lod->geometry;
    }
    const FrameGeometry& geometry = *lod_input;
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
    if (fs->lod)
        for (const HazeDesc& h : fs->lod->hazes)
            fs->hazes.emplace_back(h, [&](const std::string& m) { return material_of(m, h.name); });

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
    auto emits = [](const glm::vec3& e) { return e.x > 0 || e.y > 0 || e.z > 0; };
    for (size_t o = 0; o < objects.size(); ++o) {
        std::unique_ptr<AreaLight> al;
        if (objects[o].kind == RenderObject::Kind::Mesh) {
            const glm::vec3 e = fs->materials[objects[o].material]->emission();
            if (emits(e)) al = std::make_unique<AreaLight>(objects[o], e);
        } else if (objects[o].kind == RenderObject::Kind::Instances) {
            std::vector<glm::vec3> e;
            for (int m : objects[o].prototype_material) e.push_back(fs->materials[m]->emission());
            if (std::any_of(e.begin(), e.end(), emits)) al = std::make_unique<AreaLight>(objects[o], e);
        }
        if (!al || !(al->power(0) > 0)) continue;
        fs->object_area_light[o] = al.get();
        fs->lights.push_back(std::move(al));
    }
    for (auto& l : fs->lights)
        if (l->is_infinite()) fs->infinite_lights.push_back(l.get());

    // Materials that look at other materials or at the suns (snow: the host
    // its walks meet, glints).
    MaterialBinding binding;
    binding.materials = &fs->materials;
    binding.infinite_lights = &fs->infinite_lights;
    binding.infinite_light_pmf = &fs->infinite_light_pmf;
    for (const LightDesc& l : scene.lights)
        if (l.type == "sun")
            binding.suns.push_back({sun_direction(l.params), float(l.params.get_float("angular_diameter")) * kPi / 360});
    for (auto& m : fs->materials) m->bind(binding);

    // Bounding sphere of the geometry (a unit sphere if the scene is empty).
    RTCBounds b;
    rtcGetSceneBounds(fs->geometry->scene(), &b);
    float radius = 0.5f * glm::length(glm::vec3(b.upper_x - b.lower_x, b.upper_y - b.lower_y, b.upper_z - b.lower_z));
    if (!(radius > 0) || !std::isfinite(radius)) radius = 1;
    std::vector<float> power;
    for (const auto& l : fs->lights) power.push_back(std::max(0.0f, l->power(radius)));
    set_light_selection(*fs, power);
    return fs;
}

void set_light_selection(FrameScene& fs, const std::vector<float>& weights) {
    const size_t n = fs.lights.size();
    if (weights.size() != n) throw std::invalid_argument("set_light_selection: one weight per light expected");
    double total = 0;
    for (float w : weights) total += std::isfinite(w) ? std::max(0.0f, w) : 0.0f;
    fs.light_pmf.assign(n, n ? 1.0f / float(n) : 0.0f);
    if (total > 0)
        for (size_t i = 0; i < n; ++i)
            fs.light_pmf[i] = std::isfinite(weights[i]) ? float(std::max(0.0f, weights[i]) / total) : 0.0f;
    fs.light_selection = n ? std::make_unique<Distribution1D>(fs.light_pmf) : nullptr;
    auto pmf_of = [&](const Light* l) {
        for (size_t i = 0; i < n; ++i)
            if (fs.lights[i].get() == l) return fs.light_pmf[i];
        return 0.0f;
    };
    fs.infinite_light_pmf.clear();
    for (const Light* l : fs.infinite_lights) fs.infinite_light_pmf.push_back(pmf_of(l));
    fs.object_area_light_pmf.assign(fs.object_area_light.size(), 0.0f);
    for (size_t o = 0; o < fs.object_area_light.size(); ++o)
        if (fs.object_area_light[o]) fs.object_area_light_pmf[o] = pmf_of(fs.object_area_light[o]);
}

}  // namespace snowfx::render
