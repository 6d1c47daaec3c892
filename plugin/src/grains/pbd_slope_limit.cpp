// The slope limit (SolverSettings::max_slope): the free surface of a pile
// stands no steeper than the material's angle of repose.
//
// Why a rule and not friction alone: a pile's flank fails when its surface
// layer slides over the grains below, at the slope where the layer's weight
// exceeds what the bulk's internal friction holds (Coulomb's wedge; Nedderman,
// *Statics and kinematics of granular materials*, 1992, ch. 2). For snow that
// angle comes from the grains' irregular, sintering shapes. Spheres under PBD
// with the friction that makes a poured heap stand at it hold much steeper
// slopes once packed (interlocking, and the stacking mass scale that keeps
// grains from creeping): a 68° cone stayed at 64°, a column stood (docs/
// grains.md). So the material's angle is imposed where it acts, at the free
// surface: a grain on a surface steeper than max_slope is part of a failing
// layer, so this substep its contacts have kinetic friction slide_friction
// only (at most μk, no static cone; 0 by default: frictionless), and it
// slides or rolls down until it rests where the surface is no steeper than
// max_slope, where static friction holds it as before. Grains inside the
// pile are untouched, so the rule erodes an over-steep shape from its
// surface, as an avalanche does. A grain that stays put on a steep surface
// (held by its contacts' normals) may sleep unless sleep_on_steep is false.
// slide_depth thickens the failing layer by that many touching grains into
// the pile (interlocked spheres hold a one-grain layer on the one below it),
// and slide_cohesion false breaks the failing layer's cohesive bonds (a
// sheared layer does not stick; with them a packed column stood).
// What the settings do (docs/grains-piles.md): frictionless, the
// cones erode but poured piles run out below the angle and a 30° layer
// creeps where the noisy estimate reads a few grains as steep; with μk
// (0.6) the layer holds (95-98 % kept) but the cones keep their shape, and
// without sleep on steep surfaces piles no longer settle within 4 s.
//
// The free surface at a grain (start of the substep): s = the unit sum of
// the directions from each touching neighbour to the grain. A buried
// grain's neighbours surround it and cancel; a surface grain (|s| > kOpen ×
// its contacts) has them on one side, and s points out of the surface. A
// grain touching the host takes the host's normal instead (the ground under
// a pile's toe is flat whatever leans on the grain). s is then averaged
// twice over the touching neighbours' (a patch about 4 r across: one
// pocket's tilt is not the surface's); over-steep: more than max_slope from
// up (−gravity). Off by default. Only the non-rotating Gauss–Seidel
// friction slides; rotating grains' contacts on a steep surface have none.
#include "grains/pbd_solver.h"
#include "grains/pbd_solver_detail.h"

#include <cmath>
#include <vector>

namespace snowfx::plugin::grains {

namespace {

// A neighbour counts as touching within this gap (fraction of the contact
// distance): the first shell of a random packing.
constexpr float kShell = 0.15f;
// |s| per contact above which the neighbours are one-sided (a surface
// grain): 3 supports at the bottom of a pocket give about 0.8 each, a grain
// surrounded by its shell (≥ 6 contacts) well under 0.2.
constexpr float kOpen = 0.3f;
// Passes averaging the surface direction over touching neighbours.
constexpr int kSmoothing = 2;

}  // namespace

void GrainSolver::mark_steep() {
    const size_t m = ids_.size();
    steep_.assign(m, 0);
    const float g = glm::length(s_.gravity);
    if (!(s_.max_slope > 0) || !(g > 0)) return;
    const glm::vec3 up = -s_.gravity / g;
    const float cos_max = std::cos(s_.max_slope);
    auto touching = [&](size_t a, uint32_t j, glm::vec3& dir) {
        const glm::vec3 sep = x_a_[a] - x_a_[j];
        const float dist = glm::length(sep);
        if (!(dist > 0) || dist > (r_a_[a] + r_a_[j]) * (1 + kShell)) return false;
        dir = sep / dist;
        return true;
    };
    // Each surface grain's outward direction: the unit sum of the
    // directions from its touching neighbours to it; on the host, the host's
    // normal (the ground under a pile's toe is flat whatever leans on the
    // grain). Sleepers, which have no lists, have none.
    std::vector<glm::vec3> out(m, glm::vec3(0.0f));
    detail::for_grains(m, [&](size_t a) {
        if (!moves_[a]) return;
        if (near_host_[a] && host_start_[a] < r_a_[a] * (1 + kShell)) {
            glm::vec3 nrm;
            host_->distance_and_normal(x_a_[a], nrm);
            out[a] = nrm;
            return;
        }
        glm::vec3 s(0.0f), dir;
        int n = 0;
        for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k)
            if (touching(a, nbr_.list[k], dir)) s += dir, ++n;
        const float len = glm::length(s);
        if (n > 0 && len > kOpen * float(n)) out[a] = s / len;
    });
    // The surface's slope at a surface grain: its direction averaged over
    // its touching surface neighbours, twice (a patch about 4 r across: one
    // pocket's tilt is not the surface's).
    for (int pass = 0; pass < kSmoothing; ++pass) {
        std::vector<glm::vec3> sum(m, glm::vec3(0.0f));
        detail::for_grains(m, [&](size_t a) {
            if (out[a] == glm::vec3(0.0f)) return;
            glm::vec3 s = out[a], dir;
            for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k)
                if (touching(a, nbr_.list[k], dir)) s += out[nbr_.list[k]];
            const float len = glm::length(s);
            sum[a] = len > 0 ? s / len : out[a];
        });
        out.swap(sum);
    }
    detail::for_grains(m, [&](size_t a) { steep_[a] = out[a] != glm::vec3(0.0f) && glm::dot(out[a], up) < cos_max; });
    // A thicker failing layer (slide_depth): each pass adds the moving
    // grains touching a failing one, except those on the host (the ground
    // under the toe holds).
    for (int pass = 0; pass < s_.slide_depth; ++pass) {
        std::vector<uint8_t> next(steep_);
        detail::for_grains(m, [&](size_t a) {
            if (steep_[a] || !moves_[a] || (near_host_[a] && host_start_[a] < r_a_[a] * (1 + kShell))) return;
            glm::vec3 dir;
            for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k)
                if (steep_[nbr_.list[k]] && touching(a, nbr_.list[k], dir)) {
                    next[a] = 1;
                    return;
                }
        });
        steep_.swap(next);
    }
}

}  // namespace snowfx::plugin::grains
