// snowfx_snow's side of the vdb library (vdb_library.h).
#include "vdb_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace snowfx::plugin {
namespace {

// The folder of the loaded snowfx_snow (its file name, from the loader),
// made absolute when the plugin's entry point is first called, so a host that
// loaded it by a relative path and then changed directory still finds it.
std::string& library_dir() {
    static std::string dir;
    return dir;
}
std::string find_library_dir() {
    static const char anchor = 0;
    Dl_info info{};
    if (!dladdr(&anchor, &info) || !info.dli_fname) return ".";
    std::string path = info.dli_fname;
    if (char* real = realpath(info.dli_fname, nullptr)) {
        path = real;
        std::free(real);
    }
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
}

bool same_table(const std::vector<ParamDef>& a, const std::vector<ParamDef>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].name != b[i].name || a[i].type != b[i].type) return false;
    return true;
}

// The vdb library's registry, opened on the first call and kept open for the
// process (like the plugin itself: its thread-locals outlive any handle).
// A failure is thrown again on every call, naming the library.
const std::vector<Generator>& vdb_registry() {
    static std::mutex mutex;
    static const std::vector<Generator>* registry = nullptr;
    std::lock_guard<std::mutex> lock(mutex);
    if (registry) return *registry;
    const std::string path = library_dir() + "/" SNOWFX_VDB_LIBRARY;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* e = dlerror();
        throw Unavailable("cannot load the plugin's OpenVDB generators (" + path + "): " + (e ? e : "unknown error"));
    }
    void* symbol = dlsym(handle, kVdbRegistrySymbol);
    if (!symbol)
        throw Unavailable(path + ": not the snowfx_snow OpenVDB library (no " + std::string(kVdbRegistrySymbol) + ")");
    const void* (*registry_of)();
    static_assert(sizeof(registry_of) == sizeof(symbol), "function and data pointers differ in size");
    std::memcpy(&registry_of, &symbol, sizeof symbol);
    const auto* list = static_cast<const std::vector<Generator>*>(registry_of());
    // A library from another build would publish other tables: refuse it rather than misread parameters.
    for (const Generator& m : vdb_generator_manifest()) {
        const Generator* g = nullptr;
        for (const Generator& x : *list)
            if (x.id == m.id) g = &x;
        if (!g || !same_table(g->params, m.params))
            throw Unavailable(path + ": generator \"" + m.id + "\" differs from this plugin's build (rebuild both)");
    }
    registry = list;
    return *registry;
}

}  // namespace

void register_vdb_generators() {
    static std::once_flag once;
    std::call_once(once, [] {
        library_dir() = find_library_dir();
        for (Generator g : vdb_generator_manifest()) {
            if (find_generator(g.id)) continue;  // the plugin has it itself
            const std::string id = g.id;
            g.run = [id](const Context& ctx, const Params& params, Output& out) {
                for (const Generator& x : vdb_registry())
                    if (x.id == id) return x.run(ctx, params, out);
                throw Unavailable("the plugin's OpenVDB library has no generator \"" + id + "\"");
            };
            register_generator(std::move(g));
        }
    });
}

}  // namespace snowfx::plugin
