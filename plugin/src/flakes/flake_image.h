// An image of a grown crystal: the relief height field lit from the upper
// left (so arms, ridges and the thick centre read as in a back-lit
// micrograph), ice in pale blue-white over a dark background, anti-aliased
// by 3×3 supersampling of the linearly interpolated lattice field (the same
// s = 1 contour the mesh follows). Linear Rec.709 RGB, row-major, top row first.
#pragma once

#include "flakes/flake_relief.h"

#include <vector>

namespace snowfx::plugin::flakes {

struct FlakeImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  // width·height·3
};

FlakeImage render_flake_image(const FlakeRaster& raster, int size);

}  // namespace snowfx::plugin::flakes
