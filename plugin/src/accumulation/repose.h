// Angle-of-repose relaxation of the snow on a heightfield.
//
// Snow slides wherever the surface gradient is steeper than tan(repose angle).
// Fluxes live on the edges between neighbouring nodes (a staggered grid): the
// edge gradient combines the difference across the edge with the average
// tangential difference, so the limit is on the gradient magnitude and piles
// come out round (a cone), not diamond-shaped. Each sweep is a Jacobi step:
// all edge fluxes are computed from the same heights, then applied, so the
// result does not depend on the thread count. Fluxes are integer snow quanta,
// taken only from the snow (never from the ground), and a node gives at most
// a quarter of its snow per edge, so mass is conserved exactly and depth
// never goes negative. Angle 0 levels the snow like water.
#pragma once

#include "accumulation/heightfield.h"

#include <cstdint>
#include <vector>

namespace snowfx::accumulation {

struct ReposeSettings {
    double angle_deg = 40.0;  // repose angle, degrees from horizontal
    double relax = 0.4;       // fraction of the excess removed per sweep (0, 0.5]
};

class ReposeSolver {
public:
    // One Jacobi sweep; returns the total snow moved (quanta, sum of |flux|).
    int64_t sweep(Heightfield& field, const ReposeSettings& settings);
    // Sweeps until a sweep moves at most `tolerance` quanta or `max_sweeps` ran;
    // returns the number of sweeps run.
    int relax(Heightfield& field, const ReposeSettings& settings, int max_sweeps, int64_t tolerance = 0);
private:
    std::vector<int64_t> flux_x_, flux_z_;  // positive: towards +x / +z
};

// Surface gradient magnitude on an edge (the quantity the solver limits),
// for tests and diagnostics: x-edge (i, j)-(i+1, j) or z-edge (i, j)-(i, j+1).
double edge_gradient_x(const Heightfield& field, int i, int j);
double edge_gradient_z(const Heightfield& field, int i, int j);

}  // namespace snowfx::accumulation
