// A planar triangle mesh with a height per vertex (the top surface of a flake
// before extrusion), its marching-triangles construction from the lattice and
// its simplification to a budget.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::flakes {

class FlakeRaster;

struct PlanarMesh {
    std::vector<glm::dvec2> xy;  // cell units, flake centre at the origin
    std::vector<double> height;  // relative half-thickness (FlakeRaster::relief)
    std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise
    // Directed boundary edges (a → b with the region on the left).
    std::vector<std::array<uint32_t, 2>> boundary_edges() const;
};

// Region s >= 1 by marching triangles on the lattice of hex centres (axial
// storage sheared: x = q + r/2, y = r·√3/2); contour points are linearly
// interpolated at s = 1 along lattice edges (kept 10 % away from the lattice
// vertices so no triangle is degenerate). Conforming and manifold: each
// lattice edge point is shared by the two triangles of that edge.
PlanarMesh contour_ice(const FlakeRaster& raster);

// Edge collapses ordered by a quadric error on (x, y, height_scale·height)
// plus outline-preserving boundary quadrics, until the extruded solid
// (2·triangles + 2·boundary edges) fits `solid_budget` triangles. Collapses
// keep the mesh a manifold with boundary (link condition, no flipped
// triangles, no isolated triangles), so the extrusion stays watertight.
void simplify(PlanarMesh& mesh, int64_t solid_budget, double height_scale);

// Triangles of the extruded solid: top + bottom caps + two per outline edge.
int64_t solid_triangle_count(const PlanarMesh& mesh);

}  // namespace snowfx::plugin::flakes
