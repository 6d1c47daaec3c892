// The solver's avalanche projection (SolverSettings::avalanche_angle; the
// projection itself is surface_avalanche.h): when it runs, and what it does
// to the grains it moves and the grains around them.
#include "grains/pbd_solver.h"
#include "grains/surface_avalanche.h"

#include <cmath>

namespace snowfx::plugin::grains {

size_t GrainSolver::avalanche() {
    const float g = glm::length(s_.gravity);
    if (!(s_.avalanche_angle > 0) || !(g > 0)) return 0;
    // Every avalanche_every substeps while grains move; once more when the
    // last of them has fallen asleep (a pile never ends asleep on a surface
    // the projection would change), and then not until something wakes.
    const bool idle = awake_ids_.empty();
    if (!idle) surface_checked_ = false;
    if (idle ? surface_checked_ : substeps_ % uint64_t(s_.avalanche_every) != 0) return 0;
    AvalancheSettings a;
    a.tan_angle = std::tan(s_.avalanche_angle);
    a.cell = s_.avalanche_cell * r_max_;
    a.baseline = s_.avalanche_baseline;
    a.max_passes = s_.avalanche_passes;
    // Heights where a dropped grain comes to rest: the surface the grain
    // tops make, loose deposits included (surface_avalanche.h).
    a.height = AvalancheSettings::Height::surface;
    // A moved grain may roll into the pocket under where it lands
    // (surface_avalanche.h), packed where the stop rule put it.
    a.pocket_reach = s_.avalanche_pocket * r_max_;
    // Grains faster than the speed of a fall through one radius are in
    // flight or flowing, not the pile's surface.
    a.rest_speed = std::sqrt(2 * g * r_max_);
    const AvalancheResult out = avalanche_surface(x_, r_, v_, host_.get(), -s_.gravity / g, a);
    if (out.moved == 0) {
        surface_checked_ = idle;
        return 0;
    }
    // Moved grains start at rest where they were dropped; they and the
    // grains around their old and new places wake (the contacts settle them).
    for (uint32_t i : out.moved_ids) v_[i] = omega_[i] = glm::vec3(0.0f);
    if (s_.avalanche_deposit) {
        // The automaton's flow stops where it puts a grain: deposited asleep.
        for (uint32_t i : out.moved_ids) {
            asleep_[i] = 1;
            slow_[i] = 0;
            anchor_[i] = x_[i];
        }
    } else {
        for (uint32_t i : out.disturbed) {
            asleep_[i] = 0;
            slow_[i] = 0;
            anchor_[i] = x_[i];
        }
    }
    rebuild_sleep_sets(sleepers_.cell());
    surface_checked_ = false;
    return out.moved;
}

}  // namespace snowfx::plugin::grains
