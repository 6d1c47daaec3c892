// The settling graph: the covered surfaces' vertices grouped into small
// patches ("nodes") about 2 r across, so that loose snow moves at the scale
// the snow itself sees (docs/cover.md: a layer does not feel relief much
// finer than its cohesion length), not at the scale of a scan's millimetre
// triangles. A node grows from a seed vertex over mesh edges to vertices
// within r of the seed that face the same way (normals within 60 degrees),
// so two sides of a thin fin, or a box's top and its wall, stay apart, and
// that are, like the seed, under open sky or not (the drip line). On a
// mesh whose edges are all longer than r every vertex is its own node and
// the graph is the mesh's.
#pragma once

#include "cover/coverage.h"

namespace snowfx::plugin::cover {

struct ClusterGraph {
    // Per fine vertex (global numbering, surfaces one after the other).
    std::vector<uint32_t> offset;          // first global vertex of each surface
    std::vector<uint32_t> node_of;         // its node
    // Per node.
    std::vector<uint32_t> member_start, member;  // CSR: its vertices (global ids)
    std::vector<uint32_t> surface;         // the surface it lies on
    std::vector<uint32_t> rep;             // the member nearest its centroid (heights, clearance)
    std::vector<uint32_t> spill;           // the member snow that reaches the node from outside leaves it by (see below)
    std::vector<glm::vec3> centroid;       // area-weighted
    std::vector<double> area;              // m^2
    std::vector<glm::vec3> support, normal;  // area-weighted means, unit: the face snow rests on, the surface
    std::vector<glm::dvec2> boundary_out;  // horizontal outward direction where a member is on a free mesh edge, else 0
    std::vector<uint32_t> nb_start, nb;    // neighbours (CSR)
    std::vector<float> hdist, dist;        // per neighbour: horizontal and 3D distance between representatives
    std::vector<uint32_t> tri_start, tri;  // per node: incident node triangles (CSR)
    std::vector<uint32_t> tris;            // 3 nodes per triangle (fine triangles over three distinct nodes)
    size_t size() const { return surface.size(); }
};

// A node's spill member: snow reaches a node that cannot carry it (a wall, an
// overhang's underside) over its rim, from a neighbour that faces up, and
// falls from there, not from the node's middle: the highest member with a
// fine edge to a vertex of another node whose support faces up (y >
// kFacesUp), the lowest id among equals; the representative if there is none.
// On a 2 cm patch under an eave the middle can lie over a post that holds
// the eave up, where a fall ray starts inside the post (issue 25).
constexpr float kFacesUp = 0.05f;

// `radius` (m): how far a node reaches from its seed.
ClusterGraph build_clusters(const std::vector<CoveredSurface>& surfaces, double radius);

// Settles loose snow given per fine vertex (kg) over the nodes of `g`
// (settle.cpp; settle_loose_snow builds the graph and calls this).
Settled settle_on(const ClusterGraph& g, std::vector<CoveredSurface>& surfaces, const core::RayScene& scene,
                  const CoverSettings& s, double spacing, double scene_scale,
                  const std::vector<std::vector<double>>& loose_kg, const Context* ctx);

// The radius of the patches whose tilt decides how much of the deposit stays
// and over which the rest settles (stability.cpp, settle.cpp): half the
// spacing, or the cohesion length (cohesion * depth, half the depth by
// default) when that is larger.
double retention_radius(const CoverSettings& s, double spacing);

}  // namespace snowfx::plugin::cover
