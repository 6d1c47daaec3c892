// Snowflake aggregates: clumps of single crystals stuck together where they
// touched while falling (real flakes of 2–10 mm are mostly these; Hobbs,
// Chang and Locatelli 1974 count from a few to ~100 crystals per aggregate).
//
// A clump grows one crystal at a time: each new crystal, a copy of one of the
// given crystal meshes at a random orientation (uniform rotation), is centred
// at crystal_spacing · (crystal diameter) from a random crystal already in the
// clump, in a random direction, and kept if no crystal centre lies closer
// than half that spacing (so crystals interlock at their arms instead of
// stacking). The result is recentred on its crystals' mean; its largest
// dimension is measured, not imposed. The mesh is the union of the crystals'
// closed meshes (they may overlap: ray tracing needs no boolean union).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace snowfx::plugin::flakes {

struct CrystalMesh {
    const std::vector<glm::vec3>* positions;
    const std::vector<uint32_t>* indices;
    double diameter;  // its tip-to-tip size, m
};

struct AggregateParams {
    int crystals = 8;
    double crystal_diameter = 2e-3;  // m, each crystal's size in the clump
    // Centre distance to the crystal it sticks to, in crystal diameters: the
    // crystals interlock deeply, so a clump shows ~0.3 of the disc of its
    // largest dimension, as measured for aggregates (docs/snowfall.md).
    double crystal_spacing = 0.25;
    uint64_t seed = 0;
    int index = 0;                   // which aggregate (random numbers from (seed, index) only)
};
void validate(const AggregateParams& p);  // throws InvalidArgument

struct AggregateMesh {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    double diameter = 0;  // largest dimension (m): 2 × the farthest vertex from the centre
};

AggregateMesh build_aggregate(const std::vector<CrystalMesh>& crystals, const AggregateParams& p);

}  // namespace snowfx::plugin::flakes
