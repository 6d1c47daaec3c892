#include "snowfx/plugin.h"
extern "C" SNOWFX_EXPORT snowfx_status snowfx_plugin_entry(uint32_t, uint32_t, const snowfx_plugin_api** api, const char** error) { if (api) *api = nullptr; if (error) *error = "not implemented"; return SNOWFX_ERROR_INTERNAL; }
