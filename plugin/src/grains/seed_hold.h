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
// A layer on a face holds less than a pile's flank: the pile's angle is
// the grains' interlocking, a layer on a face stands on the host contact's
// friction alone. Infinite slope (Nedderman 1992 §2; Craig, "Soil
// mechanics", the infinite slope): a layer of depth h, unit weight γ and
// cohesion c slides on its base when tan θ > tan φ + c / (γ h cos²θ). The
// grains' cohesion term is small against that: in the thick-layer survey
// (survey_plugin_grains_slope thickness=..., docs/grains-speed.md) layers of
// 5, 10, 20 and 40 r of the granular preset at r = 1 mm held 30° and slid
// at 35° alike, so the depth does not enter. A layer set moving (the fill
// compacts as it settles) stops only below the kinetic friction angle
// atan μk (31° for μk 0.6): that is the face angle (hold_angles).
//
// The rule, per seed (after compact_seeds, heights along `up`):
//  - held when its column's floor is the host at a slope no steeper than
//    the face angle (HoldAngles::face);
//  - also held when it stands on the host (a face up to 90°) and leans on
//    held snow as a pile would: some held grain j within kHoldReach radii
//    across up whose column's floor is no higher than this one's (a concave
//    corner: the steep face rises from the floor that holds) and whose
//    column's compacted top, raised by the pile's angle over the distance
//    across, reaches this grain's top (top_i <= top_j + d_ij tan(wedge)). This
//    keeps the wedge of snow in a corner or a bowl, not the snow over a
//    convex edge or down a dome's flank (there the floors that hold are
//    higher);
//  - every other seed (on a steeper face, over air or an overhang) is not
//    seeded.
// Deterministic whatever the thread count (one seed per task).
#pragma once

#include "cover/settings.h"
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

// The rule's two angles (rad): the steepest face a layer keeps, and the
// wedge's slope in a corner (a pile's flank: the preset's angle of repose).
struct HoldAngles {
    float face, wedge;
};

// A preset's: the face no steeper than the kinetic friction angle atan μk
// nor the pile's angle; the wedge at the pile's angle (rad).
HoldAngles hold_angles(float pile_angle, float kinetic_friction);

// The cover's angle of repose (deg) for a mold the grains fill (source
// 'mold'): the cover keeps its full deposit on faces up to its angle − 5°
// and tapers to a dusting at its angle (cover/stability.cpp), so at the
// face angle + 5° its full deposit ends where the faces stop holding seeds.
inline double cover_repose_deg(const HoldAngles& angles) {
    return glm::degrees(double(angles.face)) + cover::kReposeTaperDeg;
}

// The seeds (x, y, z, r) in their columns (compact_seeds's at `packing`,
// same order).
SeedHold hold_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec4>& grains, float packing,
                    const HoldAngles& angles, const glm::vec3& up = kUp);
// Both angles max_slope (rad).
inline SeedHold hold_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec4>& grains,
                           float packing, float max_slope, const glm::vec3& up = kUp) {
    return hold_seeds(columns, grains, packing, HoldAngles{max_slope, max_slope}, up);
}

// Removes the seeds (and their columns) that `hold` does not keep, in order.
void drop_unheld(const SeedHold& hold, std::vector<glm::vec4>& grains, std::vector<SeedColumn>& columns);

}  // namespace snowfx::plugin::grains
