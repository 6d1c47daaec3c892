// Where snow that fell onto a sheltered patch comes to rest (settle.cpp).
// A sheltered patch (its whole fall cone blocked) gets snow only by falls
// from directly above it: off the rim of the overhang that shelters it. That
// snow lands at the drip line under the rim, not over the whole patch; the
// patch is about the depth across (cluster_graph.h), several sample spacings,
// and spreading the fall evenly over it would carry snow that far in under
// the overhang (issue 25: 0.044 kg on the dragon). So each landing builds a
// small cone at the angle of repose around the vertex it hit.
#pragma once

#include "cover/coverage.h"

#include <cstdint>
#include <vector>

namespace snowfx::plugin::cover {

struct Landing {
    uint32_t vertex;  // the fine vertex (index within its surface) the fall hit
    double kg;
};

// Adds `kg` (the snow the patch carries now) to `c.thickness` over the patch's
// fine vertices `members` (indices within c), as repose cones (slope
// `tan_repose`) around the landings, each its share of `kg` in proportion to
// its mass; a cone that outgrows the patch rises over it. Mass is kept
// exactly (to rounding).
void pile_at_landings(CoveredSurface& c, const std::vector<uint32_t>& members, const std::vector<Landing>& landings,
                      double kg, double tan_repose, double density);

}  // namespace snowfx::plugin::cover
