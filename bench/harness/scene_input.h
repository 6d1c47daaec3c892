// Renderer benchmarks' scenes: a scene file read with the renderer's and the
// plugins' parameter tables, as `snowfx render` reads it (without the CLI's
// memory checks and OCIO view check, which benchmarks do not measure).
#pragma once

#include "host/plugin_host.h"
#include "render/api.h"
#include "scene/scene_loader.h"

#include <string>

namespace snowfx::bench {

inline Scene load_bench_scene(const std::string& file, host::PluginRegistry& plugins) {
    SceneSchemas s;
    s.material_types = render::material_types;
    s.material = render::material_params;
    s.light_types = render::light_types;
    s.light = render::light_params;
    s.generator = [&plugins](const std::string& p, const std::string& g) -> const ParamTable& {
        return plugins.generator_params(p, g);
    };
    return load_scene(file, s, {});
}

}  // namespace snowfx::bench
