// Loads a scene file (schema version 1) strictly: every key is known, every
// value has the right type and range, every reference (material, target
// object) exists. Errors are InputError("FILE: /json/path: ...").
//
// The loader knows the parameter tables of primitives itself; material,
// light and generator tables come from their owners (renderer, plugin host)
// through SceneSchemas, so the scene library depends on neither.
#pragma once

#include "scene/overrides.h"
#include "scene/scene.h"

#include <functional>
#include <string>
#include <vector>

namespace snowfx {

struct SceneSchemas {
    std::function<std::vector<std::string>()> material_types;
    std::function<const ParamTable*(const std::string& type)> material;  // nullptr: unknown
    std::function<std::vector<std::string>()> light_types;
    std::function<const ParamTable*(const std::string& type)> light;
    // The parameter table of a plugin's generator. Throws InputError (a
    // sentence, without file or path: the loader adds them) when the plugin
    // cannot be loaded or has no such generator.
    std::function<const ParamTable&(const std::string& plugin, const std::string& generator)> generator;
    // Optional: throws InputError (a sentence) when a generator's "plugin"
    // value cannot be used (not a plugin name, cannot be loaded); reported
    // at /generators/N/plugin.
    std::function<void(const std::string& plugin)> plugin;
};

// Reads, overrides and validates `file`. Relative paths inside it are
// resolved against its folder; render/output stays relative to the
// current directory (it is a command-line concern).
Scene load_scene(const std::string& file, const SceneSchemas& schemas, const std::vector<Override>& overrides = {});

// The same from text already in memory; `file` is only used in messages.
Scene load_scene_text(const std::string& text, const std::string& file, const std::string& base_dir,
                      const SceneSchemas& schemas, const std::vector<Override>& overrides = {});

}  // namespace snowfx
