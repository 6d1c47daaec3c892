// Wind redistribution of lying snow (the seed paper's wind smoothing).
//
// Along the wind direction, wherever the surface descends downwind more
// steeply than a threshold angle, part of the excess is carried to the
// downwind neighbour(s) (split between the x and z neighbours by the wind's
// components). Lee slopes end up gentle (at most the threshold) while slopes
// facing the wind keep their steepness. Jacobi, integer quanta, closed
// borders: mass is conserved exactly and the result is thread-count independent.
#pragma once

#include "accumulation/heightfield.h"

#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

struct DriftSettings {
    double wind_x = 1.0, wind_z = 0.0;  // wind direction in x-z (normalised internally)
    double threshold_deg = 15.0;       // lee slopes steeper than this lose snow downwind
    double rate = 0.3;                 // fraction of the excess moved per sweep (0, 0.5]
};

class DriftSolver {
public:
    // One sweep; returns the snow moved (quanta).
    int64_t sweep(Heightfield& field, const DriftSettings& settings);
private:
    std::vector<int64_t> out_x_, out_z_;
};

}  // namespace snowfx::plugin::accumulation
