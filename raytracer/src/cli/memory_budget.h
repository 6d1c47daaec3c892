// What a render will allocate, estimated before it does (scene/memory_limit.h):
// the scene text before it is parsed, then the film and the scene's objects
// (tessellated primitives, mesh files, their Embree BVH) once it is loaded.
// Generators check their own outputs in the plugin (snowfx_host.memory_limit).
#pragma once

#include "scene/scene.h"

#include <cstdint>
#include <string>

namespace snowfx::cli {

// Throws InputError when parsing `file` would need more than `limit`.
void check_scene_text_memory(const std::string& file, uint64_t limit);

// Throws InputError naming the object (/objects/N/resolution ...) or the
// film (/render/width) whose estimate exceeds `limit`, or the sum of them.
// `film`: count the film (render; not generate), `checkpoints`: and the
// snapshot a checkpoint or resume holds beside it.
void check_frame_memory(const Scene& scene, bool film, bool checkpoints, uint64_t limit);

}  // namespace snowfx::cli
