// The generators of snowfx_snow_vdb (the areas that link OpenVDB), as
// snowfx_snow publishes them. Their descriptions are compiled in (a manifest
// generated at build time from the vdb library itself), so loading the plugin
// never loads OpenVDB; their run functions open the vdb library, next to
// snowfx_snow, on the first run of one of them and call its generator.
#pragma once

#include "abi/generator.h"

#include <vector>

namespace snowfx::plugin {

// Exported by snowfx_snow_vdb; its value is a `const std::vector<Generator>*`.
constexpr const char* kVdbRegistrySymbol = "snowfx_snow_vdb_generators";

// The manifest: every generator of snowfx_snow_vdb without its run function
// (generated: build/plugin/vdb_manifest.cpp).
std::vector<Generator> vdb_generator_manifest();

// Registers, once, each manifest generator the plugin does not have itself,
// with a run function that forwards to the vdb library's.
void register_vdb_generators();

}  // namespace snowfx::plugin
