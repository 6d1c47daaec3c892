// load_cli_scene (support.h): the scene with the renderer's and the plugins'
// parameter tables. Apart from support.cpp because it needs the renderer and
// OCIO, which the snowfx executable itself does not link (command_module.h).
#include "cli/support.h"

#include "cli/memory_budget.h"
#include "color/ocio.h"
#include "render/api.h"
#include "scene/errors.h"
#include "scene/memory_limit.h"
#include "scene/scene_loader.h"

#include <algorithm>

namespace snowfx::cli {

Scene load_cli_scene(const std::string& file, const std::vector<Override>& overrides, host::PluginRegistry& plugins,
                     const SceneOptions& options) {
    // Before reading it: the scene's own memory_limit_gb is not known yet.
    check_scene_text_memory(file, memory_limit_bytes(options.memory_limit_gb.value_or(0)));
    SceneSchemas s;
    s.material_types = render::material_types;
    s.material = render::material_params;
    s.light_types = render::light_types;
    s.light = render::light_params;
    s.generator = [&plugins](const std::string& plugin, const std::string& generator) -> const ParamTable& {
        return plugins.generator_params(plugin, generator);
    };
    s.plugin = [&plugins](const std::string& plugin) {
        try {
            plugins.get(plugin);
        } catch (const host::PluginError& e) {
            throw InputError(e.what());
        }
    };
    Scene scene = load_scene(file, s, overrides);
    if (options.memory_limit_gb) scene.render.memory_limit_gb = *options.memory_limit_gb;
    scene.render.memory_limit_gb = double(memory_limit_bytes(scene.render.memory_limit_gb)) / 1e9;
    // The preview's view, now rather than after the first frame is rendered.
    const std::vector<std::string> views = color::views();
    if (std::find(views.begin(), views.end(), scene.render.view) == views.end()) {
        std::string list;
        for (const auto& v : views) list += (list.empty() ? "\"" : ", \"") + v + "\"";
        throw InputError(file + ": /render/view: unknown OCIO view \"" + scene.render.view + "\" (expected one of " +
                         list + ")");
    }
    check_frame_memory(scene, options.film, options.checkpoints, memory_limit_bytes(scene.render.memory_limit_gb));
    return scene;
}

}  // namespace snowfx::cli
