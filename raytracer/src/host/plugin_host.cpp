#include "host/plugin_host.h"

#include "host/library_file.h"
#include "scene/errors.h"

#include <cctype>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>

namespace snowfx::host {

namespace {
// A struct from the plugin holds `field` when its struct_size covers it.
#define SNOWFX_HAS_FIELD(ptr, type, field) \
    ((ptr)->struct_size >= offsetof(type, field) + sizeof(((type*)nullptr)->field))
}  // namespace

ParamSpec convert_param(const snowfx_param_desc& d) {
    if (!SNOWFX_HAS_FIELD(&d, snowfx_param_desc, doc))
        throw PluginError("parameter description too small (struct_size " + std::to_string(d.struct_size) + ")");
    ParamSpec s;
    s.name = d.name ? d.name : "";
    if (s.name.empty()) throw PluginError("a published parameter has no name");
    switch (d.type) {
    case SNOWFX_PARAM_BOOL: s.type = ParamType::Bool; break;
    case SNOWFX_PARAM_INT: s.type = ParamType::Int; break;
    case SNOWFX_PARAM_FLOAT: s.type = ParamType::Float; break;
    case SNOWFX_PARAM_VEC3: s.type = ParamType::Vec3; break;
    case SNOWFX_PARAM_ENUM: s.type = ParamType::Enum; break;
    case SNOWFX_PARAM_STRING: s.type = ParamType::String; break;
    default: throw PluginError("parameter " + s.name + ": unknown type " + std::to_string(int(d.type)));
    }
    for (int i = 0; i < 3; ++i) s.default_number[i] = d.default_number[i];
    s.default_string = d.default_string ? d.default_string : "";
    s.min_value = d.min_value;
    s.max_value = d.max_value;
    if (s.min_value > s.max_value) s.min_value = -1e300, s.max_value = 1e300;  // unset range
    if (d.enum_values) {
        std::string all = d.enum_values, cur;
        for (char c : all) {
            if (c == '|') s.enum_values.push_back(cur), cur.clear();
            else cur += c;
        }
        s.enum_values.push_back(cur);
    }
    if (s.type == ParamType::Enum && s.enum_values.empty())
        throw PluginError("parameter " + s.name + ": an enum without values");
    s.unit = d.unit ? d.unit : "";
    s.doc = d.doc ? d.doc : "";
    return s;
}

std::shared_ptr<Plugin> Plugin::load(const std::string& path, uint32_t abi_major, uint32_t abi_minor) {
    std::shared_ptr<Plugin> p(new Plugin());
    p->path_ = path;
    check_shared_library(path);  // a truncated file would crash the loader (SIGBUS)
    p->handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!p->handle_) {
        const char* e = dlerror();
        throw PluginError("cannot load plugin " + path + ": " + (e ? e : "unknown error"));
    }
    void* sym = dlsym(p->handle_, SNOWFX_PLUGIN_ENTRY_NAME);
    if (!sym) throw PluginError(path + ": not a snowfx plugin (no " SNOWFX_PLUGIN_ENTRY_NAME " symbol)");
    snowfx_plugin_entry_fn entry;
    static_assert(sizeof(entry) == sizeof(sym), "function and data pointers differ in size");
    std::memcpy(&entry, &sym, sizeof entry);
    const char* error = nullptr;
    snowfx_status st = entry(abi_major, abi_minor, &p->api_, &error);
    if (st != SNOWFX_OK || !p->api_)
        throw PluginError(path + ": plugin refused ABI " + std::to_string(abi_major) + "." + std::to_string(abi_minor) +
                          ": " + (error ? error : "status " + std::to_string(int(st))));
    const snowfx_plugin_api* api = p->api_;
    if (!SNOWFX_HAS_FIELD(api, snowfx_plugin_api, last_error))
        throw PluginError(path + ": plugin function table too small (struct_size " + std::to_string(api->struct_size) + ")");
    if (api->abi_major != SNOWFX_ABI_VERSION_MAJOR)
        throw PluginError(path + ": plugin ABI major version " + std::to_string(api->abi_major) + ", this host needs " +
                          std::to_string(SNOWFX_ABI_VERSION_MAJOR));
    // Every entry of the table is called without further checks: a NULL one is refused here, not met as a crash.
    const std::pair<const char*, bool> functions[] = {
        {"generator", api->generator != nullptr},     {"generate", api->generate != nullptr},
        {"result_output", api->result_output != nullptr}, {"release", api->release != nullptr},
        {"output_hash", api->output_hash != nullptr}, {"last_error", api->last_error != nullptr}};
    for (const auto& [name, present] : functions)
        if (!present) throw PluginError(path + ": plugin function table has no " + name + " function (NULL)");
    for (uint32_t i = 0; i < api->generator_count; ++i) {
        const snowfx_generator_desc* g = api->generator(i);
        if (!g || !SNOWFX_HAS_FIELD(g, snowfx_generator_desc, params) || !g->id)
            throw PluginError(path + ": generator " + std::to_string(i) + " has an invalid description");
        GeneratorInfo info;
        info.id = g->id;
        info.doc = g->doc ? g->doc : "";
        info.flags = g->flags;
        for (uint32_t k = 0; k < g->param_count; ++k) {
            try {
                info.params.push_back(convert_param(g->params[k]));
            } catch (const PluginError& e) {
                throw PluginError(path + ": generator " + info.id + ": " + e.what());
            }
        }
        p->generators_.push_back(std::move(info));
    }
    return p;
}

Plugin::~Plugin() {
    if (handle_) dlclose(handle_);
}

const GeneratorInfo* Plugin::find(const std::string& id) const {
    for (auto& g : generators_)
        if (g.id == id) return &g;
    return nullptr;
}

bool is_plugin_name(const std::string& s) {
    if (s.empty() || s.size() > 64) return false;
    for (char c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
    return true;
}

std::string plugin_library_path(const std::string& name) {
    if (name.find('/') != std::string::npos || (name.size() > 3 && name.compare(name.size() - 3, 3, ".so") == 0))
        return name;
    const char* env = std::getenv("SNOWFX_PLUGIN_DIR");
    std::string dir = env && *env ? env : SNOWFX_PLUGIN_DIR;
    return dir + "/snowfx_" + name + ".so";
}

std::shared_ptr<Plugin> PluginRegistry::get(const std::string& name) {
    auto it = plugins_.find(name);
    if (it != plugins_.end()) return it->second;
    if (!allow_paths_ && !is_plugin_name(name))
        throw PluginError("plugin \"" + name + "\": " + plugin_name_rule());
    auto p = Plugin::load(plugin_library_path(name));
    plugins_[name] = p;
    return p;
}

std::string plugin_name_rule() {
    return "expected a plugin name (letters, digits, '_', '-'), loaded as snowfx_NAME.so from $SNOWFX_PLUGIN_DIR "
           "or the installation's plugin folder; a library path is loaded only with --allow-plugin-paths";
}

const ParamTable& PluginRegistry::generator_params(const std::string& plugin, const std::string& generator) {
    std::shared_ptr<Plugin> p;
    try {
        p = get(plugin);
    } catch (const PluginError& e) {
        throw InputError(e.what());
    }
    const GeneratorInfo* g = p->find(generator);
    if (!g) {
        std::string ids;
        for (auto& x : p->generators()) ids += (ids.empty() ? "" : ", ") + x.id;
        throw InputError("plugin \"" + plugin + "\" has no generator \"" + generator + "\" (it has: " + ids + ")");
    }
    return g->params;
}

}  // namespace snowfx::host
