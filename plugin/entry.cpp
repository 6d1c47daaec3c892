// The snow plugin's one exported symbol. Everything else is hidden; the
// boundary logic lives in src/abi/c_api.cpp.
#include "abi/c_api.h"
#include "snowfx/plugin.h"

extern "C" SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor,
                                                           const snowfx_plugin_api** api, const char** error) {
    return snowfx::plugin::plugin_entry(host_abi_major, host_abi_minor, api, error);
}
