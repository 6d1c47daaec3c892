// Loading generator plugins through the C ABI (snowfx/plugin.h only):
// dlopen(RTLD_NOW | RTLD_LOCAL), the one entry point, the ABI major version
// check, and the published generator schemas converted to ParamTables so
// generator parameters in scene files go through the scene's validator.
#pragma once

#include "scene/param_table.h"
#include "snowfx/plugin.h"

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::host {

// A plugin could not be loaded or failed at run time (exit code 5).
struct PluginError : std::runtime_error { using std::runtime_error::runtime_error; };

struct GeneratorInfo {
    std::string id, doc;
    uint32_t flags = 0;
    ParamTable params;  // same order as the plugin publishes them
    bool animated() const { return (flags & SNOWFX_GENERATOR_ANIMATED) != 0; }
};

class Plugin {
public:
    // `path` is a shared library; `abi_major` is what this host claims (tests
    // pass a wrong one to see the refusal). Throws PluginError.
    static std::shared_ptr<Plugin> load(const std::string& path, uint32_t abi_major = SNOWFX_ABI_VERSION_MAJOR,
                                        uint32_t abi_minor = SNOWFX_ABI_VERSION_MINOR);
    ~Plugin();
    Plugin(const Plugin&) = delete;
    Plugin& operator=(const Plugin&) = delete;

    const snowfx_plugin_api& api() const { return *api_; }
    const std::string& path() const { return path_; }
    std::string name() const { return api_->plugin_name ? api_->plugin_name : ""; }
    std::string version() const { return api_->plugin_version ? api_->plugin_version : ""; }
    const std::vector<GeneratorInfo>& generators() const { return generators_; }
    const GeneratorInfo* find(const std::string& id) const;

private:
    Plugin() = default;
    void* handle_ = nullptr;
    const snowfx_plugin_api* api_ = nullptr;
    std::string path_;
    std::vector<GeneratorInfo> generators_;
};

// The library a plugin value names: a path (contains '/' or ends in .so) as
// is; otherwise NAME -> $SNOWFX_PLUGIN_DIR or the build's plugin folder /
// snowfx_NAME.so ("snow" is the bundled snow plugin).
std::string plugin_library_path(const std::string& name);

// Security: a scene file is data, so it may only name a plugin (letters,
// digits, '_', '-'), resolved in the trusted folders above; a path would let
// a downloaded scene run any library's code (its constructors run inside
// dlopen, before any check). Paths need the command line's explicit
// --allow-plugin-paths (PluginRegistry(true)). See docs/security.md.
bool is_plugin_name(const std::string& value);
std::string plugin_name_rule();  // the rule above, for messages

// Converts one published parameter description (checks its struct_size).
ParamSpec convert_param(const snowfx_param_desc& d);

// Loaded plugins by scene name, loaded once per process.
class PluginRegistry {
public:
    // allow_paths: a "plugin" value that is a path is loaded (else refused, see is_plugin_name).
    explicit PluginRegistry(bool allow_paths = false) : allow_paths_(allow_paths) {}
    bool allows_paths() const { return allow_paths_; }
    std::shared_ptr<Plugin> get(const std::string& name);
    // For SceneSchemas::generator: throws InputError with a sentence.
    const ParamTable& generator_params(const std::string& plugin, const std::string& generator);

private:
    bool allow_paths_ = false;
    std::map<std::string, std::shared_ptr<Plugin>> plugins_;
};

}  // namespace snowfx::host
