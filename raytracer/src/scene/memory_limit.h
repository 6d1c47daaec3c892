// Memory bounded before it is allocated: what a scene asks for (a film, a
// tessellated primitive, a mesh file, the scene text itself, a generator's
// output) is estimated first and refused over the limit, with a one-line
// InputError naming the file, the JSON path, the estimate and the limit:
//   scene.json: /render/width: a 65536x65536 frame would need an estimated
//   335.0 GB, above the memory limit of 19.9 GB (--memory-limit GB or
//   /render/memory_limit_gb)
// instead of failing after gigabytes (or being killed by the OOM killer).
// The limit: `--memory-limit GB`, else the scene's render/memory_limit_gb,
// else 80 % of the machine's memory (or of the cgroup's limit when lower).
// Generators get it through snowfx_host.memory_limit and check their own.
#pragma once

#include "snowfx/common/memory_limit.h"

#include <cstdint>
#include <string>

namespace snowfx {

// 80 % of physical memory, or of the cgroup (v2 memory.max / v1) limit, and
// "19.9 GB" (1 GB = 1e9 bytes): shared with the plugin's generators.
using common::default_memory_limit;
using common::format_gb;
// `gb` > 0: gb * 1e9 bytes; else default_memory_limit().
uint64_t memory_limit_bytes(double gb);

// Throws InputError "FILE: JSON_PATH: WHAT would need an estimated X, above
// the memory limit of Y (...)" when bytes > limit (NaN and inf included).
void check_memory(const std::string& file, const std::string& json_path, const std::string& what, double bytes,
                  uint64_t limit);

}  // namespace snowfx
