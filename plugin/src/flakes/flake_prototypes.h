// Flake prototypes as generator outputs: N variations of one flake, each grown,
// meshed (material "ice") and optionally imaged, streamed one at a time.
// Shared by the "flakes" generator and the "snowfall" generator, which
// instances them. The parameter table (flake_params) is documented in
// flakes_generator.cpp.
#pragma once

#include "abi/generator.h"
#include "flakes/flake_mesh.h"
#include "flakes/flake_variations.h"

#include <vector>

namespace snowfx::plugin::flakes {

struct FlakeSettings {
    GrowthParams growth;
    VariationSpread spread;
    int count = 1;
    FlakeMeshParams mesh;
    int image_size = 256;  // 0: no images
};

// The flake parameters; `count_default` is the default of "flake_count".
std::vector<ParamDef> flake_params(int count_default, double diameter_default);
FlakeSettings flake_settings(const Params& p, uint64_t seed);

// Appends prototypes "flake_<i>" (and images "flake_<i>") to `out`, plus stats
// flake_<i>.steps / .fill_fraction / .triangles and flakes_grid_bytes (peak
// growth grid; one grid at a time whatever the count).
void append_flake_prototypes(const FlakeSettings& s, const Context* ctx, Output& out);

}  // namespace snowfx::plugin::flakes
