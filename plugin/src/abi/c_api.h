// The C boundary: the function table behind snowfx_plugin_entry().
// No exception crosses it; failures return a status and set the calling
// thread's last-error string.
#pragma once

#include "snowfx/plugin.h"

namespace snowfx::plugin {

// The table (built once; valid for the plugin's lifetime).
const snowfx_plugin_api* plugin_api();

// The entry point's logic, so it can be tested without dlopen.
snowfx_status plugin_entry(uint32_t host_major, uint32_t host_minor, const snowfx_plugin_api** api,
                           const char** error);

}  // namespace snowfx::plugin
