// The surface graph of every covered target, numbered globally: the
// neighbours and incident triangles of each vertex, and the outward
// horizontal direction at free-boundary vertices. Used by the settling of
// loose snow (settle.cpp) and the cohesion of its top (cohesion.cpp).
#pragma once

#include "cover/coverage.h"

namespace snowfx::plugin::cover {

// All targets' vertices and triangles, numbered globally.
struct SurfaceGraph {
    std::vector<uint32_t> offset;           // first global vertex of each surface
    std::vector<uint32_t> nb_start, nb;     // neighbours (CSR, global ids)
    std::vector<uint32_t> tri_start, tri;   // incident triangles (CSR, global triangle ids)
    std::vector<uint32_t> tris;             // 3 global vertex ids per triangle
    std::vector<glm::dvec2> boundary_out;   // horizontal outward direction at free-boundary vertices, else 0
    std::vector<uint8_t> free_edge;         // per nb entry: the edge belongs to one triangle only
    uint32_t surface_of(uint32_t v) const;  // index of the surface vertex v belongs to
};

SurfaceGraph build_graph(const std::vector<CoveredSurface>& surfaces);
SurfaceGraph build_graph(const CoveredSurface& surface);
// The same without the incident triangles, the free-boundary directions and
// the free-edge marks (tri_start, tri, boundary_out and free_edge left
// empty): the rows cohesion reads, at a quarter of the cost.
SurfaceGraph build_neighbours(const CoveredSurface& surface);

}  // namespace snowfx::plugin::cover
