// Assembles one frame's FrameGeometry: scene objects (primitives tessellated
// and mesh files loaded once, shared across frames) placed for the frame
// (turntable applied), plus generator outputs. Generators flagged
// SNOWFX_GENERATOR_ANIMATED run every frame with the frame's time; the
// others run once per process on the rest pose (static_output() is the one
// place the on-disk cache plugs in) and follow the turntable object they
// came from. Each generator run is one trip: prepare() a GeneratorJob
// (plugin entry, inputs), then the cache lookup, the run and the store.
#pragma once

#include "cache/generator_cache.h"

#include "host/generator_run.h"
#include "host/plugin_host.h"
#include "scene/scene.h"

#include <map>
#include <memory>
#include <optional>

namespace snowfx::host {

class FrameBuilder {
public:
    FrameBuilder(const Scene& scene, PluginRegistry& plugins, HostServices services = {});

    CameraDesc camera(int frame) const;
    // Everything the renderer draws at `frame`.
    FrameGeometry build(int frame);
    // Only the generators' outputs at `frame` (for `snowfx generate`).
    FrameGeometry generated(int frame);
    // The scene object meshes, in object space (loaded on first use).
    std::shared_ptr<const TriangleMesh> object_mesh(size_t index);

private:
    // Objects placed at `frame`; rest_pose ignores the turntable.
    std::vector<MeshObject> place_objects(int frame, bool rest_pose);
    std::vector<GeneratorMesh> generator_inputs(size_t g, const std::vector<MeshObject>& placed) const;
    GeneratorTime time_of(int frame) const;
    uint32_t object_id_of_generator(size_t g) const { return uint32_t(scene_.objects.size() + 1 + g); }
    // Generator g's plugin entry, looked up once per process.
    const GeneratorInfo& info(size_t g);
    // Generator g's job at `frame`: its inputs built once, for the cache's
    // hash and the run alike.
    std::unique_ptr<GeneratorJob> prepare(size_t g, int frame, bool rest_pose);
    const GeneratorRun& static_output(size_t g);
    // Appends generator g's outputs at `frame` to `out`.
    void add_generator(size_t g, int frame, FrameGeometry& out);
    Placement turntable_placement(const glm::mat4& xf, int frame) const;

    const Scene& scene_;
    PluginRegistry& plugins_;
    HostServices services_;
    std::vector<std::shared_ptr<const TriangleMesh>> meshes_;
    std::map<std::string, std::shared_ptr<const TriangleMesh>> files_;  // one load per file
    std::map<size_t, GeneratorRun> static_runs_;
    cache::GeneratorCache cache_;  // static outputs across processes (farm chunks)
    std::vector<std::shared_ptr<Plugin>> plugin_of_;  // per generator, once resolved
    std::vector<const GeneratorInfo*> info_of_;
    uint32_t turntable_object_id_ = 0;  // 0: the turntable moves the camera (or is off)
};

}  // namespace snowfx::host
