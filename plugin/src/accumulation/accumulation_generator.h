// The "accumulation" generator (falling snow piling up on terrain, animated).
#pragma once

#include "abi/generator.h"

namespace snowfx::plugin::accumulation {

const plugin::Generator& accumulation_generator();
// Drops the per-process checkpoint (tests: "a frame computed alone").
void clear_accumulation_cache();

}  // namespace snowfx::plugin::accumulation
