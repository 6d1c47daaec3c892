// What the renderer offers the rest of snowfx: parameter tables of its
// material and light types (for the scene loader's validation and --help),
// rendering one frame, and writing its film. Everything else in render/ is
// internal to the renderer.
#pragma once

#include "scene/geometry.h"
#include "scene/param_table.h"
#include "scene/scene.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace snowfx::render {

// Types the scene file may use in "materials" / "lights", with their tables.
std::vector<std::string> material_types();
const ParamTable* material_params(const std::string& type);  // nullptr: unknown type
std::vector<std::string> light_types();
const ParamTable* light_params(const std::string& type);

struct Film;  // below; FrameJob::resume refers to it

struct FrameJob {
    const Scene* scene = nullptr;          // materials, lights, render settings
    const FrameGeometry* geometry = nullptr;
    CameraDesc camera;                     // this frame's camera (turntable applied)
    int frame = 1;
    int spp = 16;
    uint64_t seed = 0;
    int threads = 0;                       // 0: all cores
    std::function<void(double fraction)> progress;  // may be null; called from one thread
    const std::atomic<bool>* cancel = nullptr;      // set: stop soon, film is partial
    // Checkpoint/resume (docs/farm.md). A partial film of this same job (the
    // caller checks its metadata): pixels its "checkpoint" layer marks done
    // are copied verbatim, the others rendered; the result is bit-identical
    // to an uninterrupted render.
    const Film* resume = nullptr;
    // When > 0 and `checkpoint` is set: every checkpoint_seconds a background
    // thread passes `checkpoint` a snapshot of the completed pixels (a partial
    // film with its "checkpoint" layer), while the render goes on.
    double checkpoint_seconds = 0;
    std::function<void(const Film& snapshot)> checkpoint;
    // Copied into the metadata of the film and of every snapshot (e.g. what
    // identifies the scene, so a checkpoint is only resumed by its own job).
    std::map<std::string, std::string> metadata;
};

// Film: per-pixel beauty plus AOVs and what statistics tests need.
struct Film {
    int width = 0, height = 0;
    // name -> interleaved float channels (width*height*channel_count)
    struct Layer { std::vector<std::string> channels; std::vector<float> data; };
    std::map<std::string, Layer> layers;   // "beauty" (R,G,B), "albedo", "normal", "depth", "object_id", "variance", "spp" ...
    bool partial = false;
    uint64_t nan_samples = 0, inf_samples = 0;
    double seconds = 0;
    std::map<std::string, std::string> metadata;
};

// Renders one frame. Throws std::runtime_error with context on failure.
Film render_frame(const FrameJob& job);

// Float channels per pixel of a film (every layer), for memory estimates.
size_t film_channels();

// Writes a multi-channel float EXR through a temporary file and rename.
// Throws std::runtime_error naming the path on failure.
void write_exr(const Film& film, const std::string& path);
// Writes an 8-bit PNG of the beauty through the OCIO view, same temp+rename.
void write_png(const Film& film, const std::string& path, const std::string& view, double exposure);

}  // namespace snowfx::render
