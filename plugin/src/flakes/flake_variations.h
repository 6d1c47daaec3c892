// Variations of one flake: N parameter sets near a base set, each grown in
// turn and handed to the caller, so memory stays that of one grid whatever N.
//
// The seed's generator (winter-scenes-pipeline 5.6) drew α, β and the
// background randomness from ranges that widened with the frame number, so
// later variations drifted off the habit and exploded in time and memory.
// Here every variation is a bounded offset of the base (Reiter: α ± 0.001
// keeps the silhouette and growth speed but changes the side branches):
//   α_i = α + δα·u,  β_i = β + δβ·u',  γ_i = γ·(1 + δγ·u''),  noise_i = noise + δn·ξ
// with u, u', u'' uniform in [−1, 1] and ξ in [0, 1), from (seed, i) only;
// variation 0 is the base itself. Results are clamped to the valid ranges.
#pragma once

#include "flakes/flake_growth.h"

#include <cstdint>
#include <functional>

namespace snowfx::plugin::flakes {

struct VariationSpread {
    double alpha = 0.002;   // δα, absolute
    double beta = 0.002;    // δβ, absolute
    double gamma = 0.1;     // δγ, relative
    double noise = 0.0;     // δn, absolute (background randomness)
};
void validate(const VariationSpread& v);  // throws InvalidArgument

GrowthParams variation(const GrowthParams& base, const VariationSpread& spread, int index);

// Grows variations 0 .. count−1 one after the other and calls `use` with each
// (the field is released before the next one grows).
void for_each_variation(const GrowthParams& base, const VariationSpread& spread, int count,
                        const std::function<void(int index, const FlakeField& field)>& use,
                        const std::function<void(const std::string&)>& warn = {},
                        const std::function<void(int step)>& on_step = {});

}  // namespace snowfx::plugin::flakes
