// Triangle-mesh helpers shared by the generators: normals, welding,
// conforming subdivision to an edge length, and closed-surface checks.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <functional>
#include <vector>

namespace snowfx::plugin::core {

struct TriMesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;  // 3 per triangle
    // Per-vertex float channels carried through welding and subdivision
    // (interpolated linearly at new vertices). Each has positions.size() values.
    std::vector<std::vector<float>> channels;
    size_t triangle_count() const { return indices.size() / 3; }
};

// Area-weighted vertex normals (unit; zero for isolated vertices).
std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

// Merges vertices with bit-identical positions (channels of the first kept)
// and drops triangles that become degenerate.
void weld_exact(TriMesh& mesh);

// Splits edges longer than `max_edge` (red-green refinement: a triangle with
// 1, 2 or 3 split edges becomes 2, 3 or 4 triangles, so the result has no
// T-junctions) until none is longer, or the vertex count would pass
// `max_vertices`. Deterministic. Returns the number of passes done.
// `poll` (may be empty) is called about every million triangles: it throws to stop.
int subdivide_to_edge_length(TriMesh& mesh, float max_edge, size_t max_vertices,
                             const std::function<void()>& poll = {});

// Graded refinement (mesh_refine.cpp): splits triangles by longest-edge
// bisection (with the closure that keeps the mesh conforming) until no edge
// is longer than max_edge(its midpoint), or the vertex count would pass
// max_vertices. Angles stay bounded below whatever the grading; orientation
// is kept; channels are interpolated. Deterministic. Returns the passes done.
int refine_longest_edge(TriMesh& mesh, const std::function<float(const glm::vec3&)>& max_edge, size_t max_vertices);

// Removes zero-area triangles (height below `height` times the longest edge)
// of a welded mesh without changing its topology class: a cap (a vertex on
// the opposite edge) is flipped with its neighbour across that edge, which
// covers the same ground; a needle (an edge far shorter than the others) is
// collapsed when the link condition allows. Returns the repairs made.
size_t repair_degenerate(TriMesh& mesh, double height = 1e-6);

// Per-vertex area: one third of the area of every incident triangle.
std::vector<double> vertex_areas(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

// Topology of a triangle mesh seen as the boundary of a solid.
struct ClosedMeshReport {
    size_t boundary_edges = 0;      // edges used by one triangle
    size_t nonmanifold_edges = 0;   // edges used by more than two
    size_t misoriented_edges = 0;   // two-triangle edges traversed the same way by both
    size_t nonmanifold_vertices = 0;  // a vertex whose triangle fan is not one disk
    size_t degenerate_triangles = 0;  // repeated index
    double volume = 0;              // signed (divergence theorem); > 0 when outward oriented
    bool watertight() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
    bool manifold() const { return watertight() && nonmanifold_vertices == 0 && degenerate_triangles == 0; }
    bool oriented() const { return misoriented_edges == 0; }
};
ClosedMeshReport check_closed_mesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

}  // namespace snowfx::plugin::core
