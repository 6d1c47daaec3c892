// Parameter tables standing in for the renderer's and the plugin's in the
// scene library's tests (test_scene links the scene library only). They
// mirror the real "diffuse", "sky" and "cover" tables' names and ranges, so
// the bad scenes in data/ fail with the same messages under `snowfx render`.
#pragma once

#include "scene/errors.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"

namespace snowfx::test {

inline SceneSchemas fake_schemas() {
    static const ParamTable diffuse = {
        ParamRow::bounded_vec3("color", ParamType::Texture, {0.8, 0.8, 0.8}, 0, 1, "", "reflectance"),
        ParamRow::bounded_vec3("emission", ParamType::Color, {0, 0, 0}, 0, 1e300, "", "emitted radiance")};
    static const ParamTable sky = {ParamRow::bounded_vec3("radiance", ParamType::Color, {1, 1, 1}, 0, 1e6, "", "radiance")};
    static const ParamTable sun = {ParamRow::number("elevation", ParamType::Float, 45, -90, 90, "deg", "elevation")};
    static const ParamTable cover = {
        ParamRow::number("depth", ParamType::Float, 0.1, 0, 1000, "m", "depth"),
        ParamRow::number("rays", ParamType::Int, 64, 1, 4096, "", "rays"),
        ParamRow::number("sample_spacing", ParamType::Float, 0, 0, 1e6, "m", "spacing"),
        ParamRow::bounded_vec3("fall_direction", ParamType::Vec3, {0, -1, 0}, -1e6, 1e6, "", "direction")};
    SceneSchemas s;
    s.material_types = [] { return std::vector<std::string>{"diffuse"}; };
    s.material = [](const std::string& t) { return t == "diffuse" ? &diffuse : nullptr; };
    s.light_types = [] { return std::vector<std::string>{"environment", "point", "sky", "sun"}; };
    s.light = [](const std::string& t) { return t == "sky" ? &sky : t == "sun" ? &sun : nullptr; };
    s.generator = [](const std::string& plugin, const std::string& id) -> const ParamTable& {
        if (plugin != "snow") throw InputError("cannot load plugin " + plugin);
        if (id != "cover") throw InputError("plugin \"snow\" has no generator \"" + id + "\" (it has: cover)");
        return cover;
    };
    return s;
}

}  // namespace snowfx::test
