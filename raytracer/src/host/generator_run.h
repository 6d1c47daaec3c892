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
#include <memory>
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
};

// Thrown when the host asked to cancel (the plugin returned CANCELLED).
struct GeneratorCancelled : PluginError { using PluginError::PluginError; };

struct CInputs;  // the C input structs and the storage they point into

// One generator of a scene at one frame, prepared once: the plugin and its
// generator entry (looked up once), the placed objects it reads (held here,
// so the C inputs' pointers stay valid) and the C inputs built from them.
// The cache asks output_hash(); on a miss run() goes with the same inputs.
//
// `index` is the generator's index in the scene (for messages), `object_id`
// the id its outputs get. Throws PluginError naming the generator; what the
// plugin rejects as invalid (SNOWFX_ERROR_INVALID_ARGUMENT) is an InputError
// "SCENE: /generators/N/params/NAME: ..." (exit 3) when the message starts
// with a parameter's name, and a file it could not write (SNOWFX_ERROR_OUTPUT)
// an OutputError (exit 4).
class GeneratorJob {
public:
    // `meshes` point into `placed`, which the job keeps.
    GeneratorJob(std::shared_ptr<const Plugin> plugin, const GeneratorInfo& info, const Scene& scene, size_t index,
                 std::vector<MeshObject> placed, const std::vector<GeneratorMesh>& meshes, const GeneratorTime& time,
                 uint32_t object_id, const HostServices& services);
    ~GeneratorJob();
    GeneratorJob(const GeneratorJob&) = delete;
    GeneratorJob& operator=(const GeneratorJob&) = delete;

    const Plugin& plugin() const { return *plugin_; }
    const GeneratorInfo& info() const { return info_; }
    // Hash of everything that determines the output (the plugin's
    // output_hash), for the on-disk cache.
    uint64_t output_hash() const;
    GeneratorRun run() const;

private:
    std::string where() const;

    std::shared_ptr<const Plugin> plugin_;
    const GeneratorInfo& info_;
    const Scene& scene_;
    size_t index_;
    uint32_t object_id_;
    const HostServices& services_;
    std::vector<MeshObject> placed_;
    std::unique_ptr<CInputs> inputs_;
};

}  // namespace snowfx::host
