// The command module: the commands and image formats that need OpenImageIO,
// OpenColorIO or the renderer (render, compare, stats, movie, schema, ...)
// are built into snowfx_commands.so beside the executable, which the snowfx
// executable loads on first use, as it loads the snow plugin. OIIO alone
// pulls ~260 shared libraries (ffmpeg, OpenCV, libheif, LibRaw ...) whose
// mapping and relocation cost ~0.3 s per process: `snowfx flake` (PNG),
// `snowfx --version` and `snowfx flake --help` never pay it.
//
// The module has its own copy of the command registry (command.cpp): its
// commands register there when it is loaded; main.cpp looks a name up in
// the executable's registry first, then in the module's.
#pragma once

#include "cli/command.h"

#include <string>
#include <vector>

namespace snowfx::cli {

// Bumped when CommandModule changes: a module from another build is refused.
constexpr int kCommandModuleAbi = 1;

struct CommandModule {
    int abi = kCommandModuleAbi;
    const std::vector<Command>& (*commands)();  // the module's, sorted by name
    // An image through OpenImageIO in the format of `path`'s extension
    // (io::write_image_atomic): `pixels` are interleaved floats, `channels`
    // per pixel, stored as 8-bit when `eight_bit`, else as float. Returns ""
    // on success, else the error (naming the path); the target is untouched then.
    std::string (*write_image)(const std::string& path, int width, int height, int channels, const float* pixels,
                               bool eight_bit);
};

// Where the executable looks for the module: beside itself.
std::string command_module_path();

// Loads the module on the first call. Throws std::runtime_error
// "cannot load the command module PATH: WHY" when it is missing or stale.
const CommandModule& command_module();

}  // namespace snowfx::cli

// The module's one exported symbol.
extern "C" const snowfx::cli::CommandModule* snowfx_command_module();
