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
    // Wedge meshes only (else empty): per vertex, the mirror line it lies on —
    // kOnAxis (y = 0), kOnDiagonal (the 30° line), both (the centre) or none.
    std::vector<uint8_t> mirror;
    static constexpr uint8_t kOnAxis = 1, kOnDiagonal = 2;
    // Directed boundary edges (a → b with the region on the left).
    std::vector<std::array<uint32_t, 2>> boundary_edges() const;
};

// Region s >= 1 by marching triangles on the lattice of hex centres (axial
// storage sheared: x = q + r/2, y = r·√3/2); contour points are linearly
// interpolated at s = 1 along lattice edges (kept 10 % away from the lattice
// vertices so no triangle is degenerate). Conforming and manifold: each
// lattice edge point is shared by the two triangles of that edge.
PlanarMesh contour_ice(const FlakeRaster& raster);
// The same contour clipped to the wedge 0° ≤ angle ≤ 30° (axial 0 ≤ r ≤ q,
// whose 12 images under D6 tile the plane), with `mirror` set: on a 12-fold
// symmetric field its 12 images are contour_ice's mesh, and simplifying the
// wedge (keeping its mirror vertices on their lines) then unfolding it costs
// 1/12 of simplifying the whole flake and leaves the flake exactly symmetric.
PlanarMesh contour_ice_wedge(const FlakeRaster& raster);
// The 12 images of a wedge mesh (rotations by 60° and their reflections about
// the 30° line), welded along the mirror lines: a mesh of the whole flake.
PlanarMesh unfold_wedge(const PlanarMesh& wedge);
// Outline edges of a wedge mesh (boundary edges not on a mirror line) — those
// that become side walls once unfolded, 12 times.
int64_t wedge_outline_edges(const PlanarMesh& wedge);

// Edge collapses ordered by a quadric error on (x, y, height_scale·height)
// plus outline-preserving boundary quadrics, until the extruded solid
// (2·triangles + 2·boundary edges) fits `solid_budget` triangles. Collapses
// keep the mesh a manifold with boundary (link condition, no flipped
// triangles, no isolated triangles), so the extrusion stays watertight.
// A wedge mesh (mirror set) keeps its mirror vertices on their lines, and
// its budget counts only outline edges (solid_triangle_count below).
void simplify(PlanarMesh& mesh, int64_t solid_budget, double height_scale);

// Triangles of the extruded solid: top + bottom caps + two per outline edge
// (for a wedge mesh: of its own part of the solid, 1/12 of the unfolded one).
int64_t solid_triangle_count(const PlanarMesh& mesh);

}  // namespace snowfx::plugin::flakes
