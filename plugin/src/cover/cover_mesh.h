// The snow layer of a covered surface as a closed triangle mesh: the covered
// triangles offset along the normal by the local thickness (top), the host
// surface itself (bottom, reversed) and side walls along the boundary of the
// covered region. Watertight and consistently oriented (outward).
#pragma once

#include "cover/coverage.h"

namespace snowfx::plugin::cover {

// Triangles are kept when all three vertices have thickness > min_thickness.
// Per-vertex attribute "snow_depth": the local slope-normal thickness (m),
// on the top and the bottom vertex of a column alike.
// `sink` (per vertex, m; empty = none) lowers the bottom below the host
// surface along the normal: the mold smooths a prism sunk into the host and
// cuts the host away afterwards, so smoothing erodes the layer's top only,
// never a thin layer's whole depth.
// `meet_host`: a triangle whose other vertices lie inside a solid
// (CoveredSurface::inside) is kept too, so the cover runs on into a foot
// standing on it and meets the host (docs/cover.md "Snow against the host");
// the cover route does so, the mold (whose level set is cut by the host) not.
// compute_coverage marks `inside` for min_thickness = mesh_min_thickness(s).
OutMesh closed_cover_mesh(const CoveredSurface& c, double min_thickness, const std::vector<float>& sink = {},
                          bool meet_host = false);

}  // namespace snowfx::plugin::cover
