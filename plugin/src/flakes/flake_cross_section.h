// Geometric measures of a flake prototype that the snowfall needs: its ice
// volume (mass, hence melted diameter), its face area (a plate seen
// face-on), its mean silhouette area over all directions (a tumbling clump's
// mean cross-section), and its largest dimension.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace snowfx::plugin::flakes {

// Volume enclosed by a closed, consistently oriented mesh (a union of such
// meshes counts overlaps twice: aggregates overlap little).
double enclosed_volume(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& indices);
// Area of the mesh projected along `axis`, counting each covered point once
// for a plate-like mesh: half the sum of |projected triangle areas|.
double projected_face_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& indices, glm::dvec3 axis);
// Silhouette (area of the projected union, by rasterising the triangles on a
// resolution² grid over the bounding disc) along `dir`.
double silhouette_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& indices, glm::dvec3 dir,
                       int resolution = 256);
// Mean of silhouette_area over `directions` well-spread directions of a
// hemisphere (a silhouette is the same seen from both sides).
double mean_silhouette_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& indices,
                            int directions = 64, int resolution = 256);
// Largest dimension of the points seen along `dir`: the largest distance
// between two of them projected on the image plane (what a photograph of a
// flake measures as its "maximum dimension").
double projected_span(const std::vector<glm::vec3>& p, glm::dvec3 dir);
// Mean of projected_span over `directions` well-spread directions of a hemisphere.
double mean_projected_span(const std::vector<glm::vec3>& p, int directions = 64);
// Largest distance between a vertex and the centroid of the vertices, × 2.
double span(const std::vector<glm::vec3>& p);

}  // namespace snowfx::plugin::flakes
