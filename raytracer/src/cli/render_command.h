// `snowfx render`: the frame loop behind the command, callable by other
// commands (e.g. a farm task) without going through argv.
#pragma once

#include "cli/progress.h"
#include "cli/support.h"
#include "scene/overrides.h"

#include <optional>
#include <string>
#include <vector>

namespace snowfx::cli {

struct RenderOptions {
    std::string scene_file;
    std::vector<Override> overrides;
    std::optional<int> spp;
    std::optional<std::string> frames;  // frame spec; default: the scene's range
    std::optional<std::string> output;  // pattern with '#' runs; default: render/output
    std::optional<uint64_t> seed;
    int threads = 0;
    ProgressMode progress = ProgressMode::Line;
    bool skip_existing = false;
    bool resume = false;            // continue from NAME.partial.exr when it matches (cli/checkpoint.h)
    int checkpoint_seconds = 0;     // > 0: write NAME.partial.exr that often while rendering
    SceneOptions scene_options;     // --memory-limit, --allow-plugin-paths
};

// Renders every requested frame; returns the exit code (command.h).
// Throws like the scene loader; run_reporting_errors() maps that to codes.
int render_frames(const RenderOptions& options);

// "out/a_0001.exr" -> "out/a_0001.png" / "out/a_0001.partial.exr".
std::string preview_path(const std::string& exr_path);
std::string partial_path(const std::string& exr_path);

}  // namespace snowfx::cli
