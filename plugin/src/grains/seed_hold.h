// Which seeds the preset can hold where the cover put them.
//
// The cover decides where snow lies from its own samples' slope; the grains
// then sit on the host's faces under the mold, which on a curved object
// (the dragon) are often steeper. A loose layer on a face steeper than its
// angle of repose cannot stand: the pile's angle is the steepest free
// surface the grains keep, and the host's friction is the grains' own, so a
// face steeper than it holds a layer no better than a flank holds itself
// (the infinite-slope argument, Nedderman 1992, "Statics and kinematics of
// granular materials": a layer on an incline steeper than its friction
// angle cannot stand). On the 30k dragon 92 % of the seeds this rule drops
// fell off or moved more than 2 r during main's settle, against 22 % of the
// others (docs/grains-speed.md): they are not made.
//
// The rule, per seed (after compact_seeds, heights along `up`):
//  - held when its column's floor is the host at a slope no steeper than
//    max_slope (the preset's angle of repose);
//  - also held when it stands on the host (a face up to 90°) and leans on
//    held snow as a pile would: some held grain j within kHoldReach radii
//    across up whose column's floor is no higher than this one's (a concave
//    corner: the steep face rises from the floor that holds) and whose
//    column's compacted top, raised by the angle over the distance across,
//    reaches this grain's top (top_i <= top_j + d_ij tan(max_slope)). This
//    keeps the wedge of snow in a corner or a bowl, not the snow over a
//    convex edge or down a dome's flank (there the floors that hold are
//    higher);
//  - every other seed (on a steeper face, over air or an overhang) is not
//    seeded.
// Deterministic whatever the thread count (one seed per task).
#pragma once

#include "grains/grain_start.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

constexpr float kHoldReach = 4.0f;  // radii: how far a held grain props up a seed on a steep face

struct SeedHold {
    std::vector<uint8_t> held;  // per seed: 1 to keep
    size_t dropped = 0;         // seeds not held
    double dropped_m3 = 0;      // their grains' volume
};

// The seeds (x, y, z, r) in their columns (compact_seeds's at `packing`,
// same order); max_slope in rad.
SeedHold hold_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec4>& grains, float packing,
                    float max_slope, const glm::vec3& up = kUp);

// Removes the seeds (and their columns) that `hold` does not keep, in order.
void drop_unheld(const SeedHold& hold, std::vector<glm::vec4>& grains, std::vector<SeedColumn>& columns);

}  // namespace snowfx::plugin::grains
