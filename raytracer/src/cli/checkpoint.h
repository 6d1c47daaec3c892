// Checkpoint/resume of a long frame (docs/farm.md). NAME.partial.exr is both
// the frame flushed on SIGTERM/SIGINT/SIGUSR1 and the periodic checkpoint
// (--checkpoint SECONDS). `render --resume` continues from it when its
// metadata says it is this very frame of this very render: same frame, spp,
// seed, resolution, filter, max_depth, scene content (the scene file, the
// -D overrides and every file it references) and build (the snowfx
// executable and the plugins). Anything else is ignored with a one-line
// warning naming the file and the first key that differs: pixels of two
// different renders are never mixed.
#pragma once

#include "host/plugin_host.h"
#include "render/api.h"
#include "scene/overrides.h"
#include "scene/scene.h"

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace snowfx::cli {

// "snowfx:scene_hash" (scene file + overrides + referenced files) and
// "snowfx:build" (executable + plugins), as 16 hex digits each.
std::map<std::string, std::string> render_identity(const Scene& scene, const std::vector<Override>& overrides,
                                                   host::PluginRegistry& plugins);

// Every key a checkpoint must match to be resumed by `job`, most telling
// first: frame, resolution (WxH), spp, seed, filter, max_depth, then the
// job's metadata (render_identity()).
using CheckpointKeys = std::vector<std::pair<std::string, std::string>>;
CheckpointKeys checkpoint_keys(const render::FrameJob& job);

// The checkpoint at `path` when it exists and matches `expected`; otherwise
// nullopt (a file that exists but does not match, or cannot be read, warns
// on stderr naming the file and the reason).
std::optional<render::Film> load_checkpoint(const std::string& path, const CheckpointKeys& expected);

// Pixels a checkpoint marks done.
size_t done_pixels(const render::Film& checkpoint);

}  // namespace snowfx::cli
