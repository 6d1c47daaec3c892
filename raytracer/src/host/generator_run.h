// Running one generator of a scene through the plugin's C ABI: scene meshes
// and parameters go in as snowfx_mesh_in / snowfx_param_value, plugin
// outputs come back copied into FrameGeometry (so the plugin result is
// released at once). Host services: log -> stderr, progress, cancel.
#pragma once

#include "host/plugin_host.h"
#include "scene/geometry.h"
#include "scene/scene.h"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace snowfx::host {

struct HostServices {
    std::function<void(const std::string& stage, double fraction)> progress;  // may be null
    const std::atomic<bool>* cancel = nullptr;
    bool log_debug = false;
    // Folder of the on-disk cache of static generator outputs ("" = no cache);
    // see cache/generator_cache.h. The CLI passes GeneratorCache::default_dir(output).
    std::string cache_dir;
    // Bytes a generator may use (snowfx_host.memory_limit; 0: the plugin's default).
    uint64_t memory_limit = 0;
};

struct GeneratorMesh {
    const MeshObject* object = nullptr;  // world placement in object->placement.xf
    uint32_t flags = 0;                  // SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER
    std::string mask_attribute;          // passed to the plugin as "mask" ("" = none)
};

struct GeneratorTime {
    int frame = 1;
    double time = 0, shutter = 0, fps = 24;
};

struct GeneratorRun {
    FrameGeometry geometry;  // world space
    std::vector<int32_t> mesh_sources;  // per geometry.meshes: source object_id or -1
    std::vector<std::pair<std::string, double>> stats;
    uint64_t output_hash = 0;
};

// Thrown when the host asked to cancel (the plugin returned CANCELLED).
struct GeneratorCancelled : PluginError { using PluginError::PluginError; };

// `index` is the generator's index in the scene (for messages), `object_id`
// the id its outputs get. Throws PluginError naming the generator; what the
// plugin rejects as invalid (SNOWFX_ERROR_INVALID_ARGUMENT) is an InputError
// "SCENE: /generators/N/params/NAME: ..." (exit 3) when the message starts
// with a parameter's name, and a file it could not write (SNOWFX_ERROR_OUTPUT)
// an OutputError (exit 4).
GeneratorRun run_generator(const Plugin& plugin, const Scene& scene, size_t index, const std::vector<GeneratorMesh>& meshes,
                           const GeneratorTime& time, uint32_t object_id, const HostServices& services);

// Hash of everything that determines the generator's output (the plugin's
// output_hash), for the on-disk cache. Same inputs as run_generator.
uint64_t generator_output_hash(const Plugin& plugin, const Scene& scene, size_t index,
                               const std::vector<GeneratorMesh>& meshes, const GeneratorTime& time);

}  // namespace snowfx::host
