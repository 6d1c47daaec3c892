// snowfx_snow_vdb's one exported symbol: its generator registry (the areas
// that link OpenVDB: mold, grains). Not a plugin of its own — it has no
// snowfx_plugin_entry; snowfx_snow opens it on first use (vdb_library.cpp)
// and the build reads it to describe its generators (tools/vdb_manifest.cpp).
// Both are built from the same sources as this library, so the registry's
// C++ types are theirs.
#include "abi/generator.h"
#include "snowfx/plugin.h"

extern "C" SNOWFX_EXPORT const void* snowfx_snow_vdb_generators() { return &snowfx::plugin::generators(); }
