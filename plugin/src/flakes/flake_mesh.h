// The 3D flake: the ice region s >= 1 contoured (marching triangles),
// simplified to a triangle budget, given a relief (thick centre, a ridge
// along each arm, thin tips) and extruded to a closed solid of physical size.
//
// Size: the outline's largest distance from the centre is diameter/2;
// nominal thickness is diameter/aspect (real crystals: 30–100), the relief
// profile (flake_relief.h) scales it between 0.35× at the outline and 1× at the
// thickest point, symmetric about the flake plane z = 0 (the flake lies in
// the x–y plane of prototype space, centred at the origin). Watertight:
// top and bottom caps share their outline vertices with the side walls, every
// edge is used by exactly two triangles with opposite directions.
// Topology-preserving simplification cannot go below ~12 triangles per hole:
// when a hole-riddled plate (β → 1) does not fit the budget, the smallest holes
// are filled (sizes 2, 4, 8 ... cells) until it does.
#pragma once

#include "flakes/flake_growth.h"
#include "flakes/flake_relief.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace snowfx::plugin::flakes {

struct FlakeMeshParams {
    double diameter = 0.003;     // m, outline tip to tip
    double aspect = 50.0;        // diameter / nominal thickness
    int64_t triangle_budget = 4000;
    ReliefSource relief = ReliefSource::Auto;
};
void validate(const FlakeMeshParams& p);  // throws InvalidArgument naming the parameter

struct FlakeMesh {
    std::vector<glm::vec3> positions;  // m
    std::vector<uint32_t> indices;
    int64_t contour_triangles = 0;     // solid triangles before simplification
    double cell_size = 0;              // m per lattice cell
    int holes_filled = 0;              // small holes closed to meet the budget
    size_t triangle_count() const { return indices.size() / 3; }
};

FlakeMesh mesh_flake(const FlakeField& field, const FlakeMeshParams& p);
// The same from the field's raster (built once when the image needs it too;
// p.relief is the raster's). Holes are filled in a copy when needed.
FlakeMesh mesh_flake(const FlakeRaster& raster, const FlakeMeshParams& p);

}  // namespace snowfx::plugin::flakes
