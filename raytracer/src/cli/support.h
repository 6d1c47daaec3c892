// Shared pieces of the snowfx subcommands: usage errors, option parsing,
// loading a scene with the renderer's and the plugins' parameter tables,
// and mapping exceptions to the documented exit codes.
#pragma once

#include "cli/command.h"
#include "host/plugin_host.h"
#include "scene/overrides.h"
#include "scene/scene.h"

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::cli {

// A bad command line (exit code 2).
struct UsageError : std::runtime_error { using std::runtime_error::runtime_error; };

// Walks argv-style arguments: flags with values, -D overrides, positionals.
class ArgReader {
public:
    ArgReader(const std::string& command, const std::vector<std::string>& args) : command_(command), args_(args) {}
    bool done() const { return i_ >= args_.size(); }
    // The next argument; advances.
    std::string next() { return args_[i_++]; }
    // The value after an option (`--spp 64`, or `--spp=64` split by the caller).
    std::string value(const std::string& option);
    int int_value(const std::string& option, long long lo, long long hi);
    [[noreturn]] void fail(const std::string& what) const;

private:
    std::string command_;
    const std::vector<std::string>& args_;
    size_t i_ = 0;
};

// Options every scene-reading command shares (render, generate, farm submit).
struct SceneOptions {
    std::optional<double> memory_limit_gb;  // --memory-limit GB (over the scene's render/memory_limit_gb)
    bool allow_plugin_paths = false;        // --allow-plugin-paths: a generator's "plugin" may be a path
    bool film = true;                       // the command renders: the film counts in the memory estimate
    bool checkpoints = false;               // --checkpoint / --resume: a snapshot beside the film
};
// --memory-limit GB / --allow-plugin-paths (value inline after '=' or next).
bool take_scene_option(ArgReader& r, const std::string& arg, const std::optional<std::string>& inline_value,
                       SceneOptions& out);

// Loads a scene file with -D overrides; generator schemas come from `plugins`
// (made with options.allow_plugin_paths). Before parsing, the file must be a
// regular file whose parse fits the memory limit; after, the OCIO view must
// exist and the film and objects must fit it (memory_budget.h). The resolved
// limit is left in scene.render.memory_limit_gb.
Scene load_cli_scene(const std::string& file, const std::vector<Override>& overrides, host::PluginRegistry& plugins,
                     const SceneOptions& options = {});

// Runs `body`, turning exceptions into a one-line "snowfx CMD: error: ..."
// on stderr and the exit code of their kind.
int run_reporting_errors(const std::string& command, const std::function<int()>& body);

// "-D path=value" or "-Dpath=value" handling: returns true when `arg` was one.
bool take_override(ArgReader& r, const std::string& arg, std::vector<Override>& out);

bool is_help(const std::string& arg);

}  // namespace snowfx::cli
