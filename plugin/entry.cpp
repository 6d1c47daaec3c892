// The snow plugin's one exported symbol. Everything else is hidden; the
// boundary logic lives in src/abi/c_api.cpp.
#include "abi/c_api.h"
#include "snowfx/plugin.h"
#include "vdb_library.h"

#include <exception>
#include <string>

extern "C" SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor,
                                                           const snowfx_plugin_api** api, const char** error) {
    try {
        snowfx::plugin::register_vdb_generators();  // before the published schema is first built
    } catch (const std::exception& e) {
        thread_local std::string message;
        message = std::string("snowfx_snow: initialisation failed: ") + e.what();
        if (api) *api = nullptr;
        if (error) *error = message.c_str();
        return SNOWFX_ERROR_INTERNAL;
    }
    return snowfx::plugin::plugin_entry(host_abi_major, host_abi_minor, api, error);
}
