// The prototypes falling snow is drawn with: flake_count single crystals
// (Reiter variations, flake_prototypes.h) followed by aggregate_count clumps
// of those crystals (flake_aggregate.h) holding from 3 to max_crystals
// crystals (spaced geometrically, so their sizes spread), with what a
// snowfall needs to know about each: its largest dimension, ice volume and
// the disc that stands for it far from the camera (a crystal: its own face,
// normal z; a clump: twice its mean silhouette, as a tumbling disc has on
// average the same cross-section as a tumbling clump).
//
// Kept in a process-wide cache keyed by every parameter that shapes them:
// animated generators ask for them every frame.
#pragma once

#include "abi/generator.h"
#include "flakes/flake_prototypes.h"

#include <memory>
#include <vector>

namespace snowfx::plugin::flakes {

struct PopulationSettings {
    FlakeSettings crystals;          // count = flake_count; images are never made
    int aggregates = 6;              // 0: crystals only
    int max_crystals = 16;           // crystals in the largest clump
    double crystal_diameter = 2.5e-3;  // m, crystal size inside the clumps
};

struct FlakePopulation {
    std::vector<OutMesh> meshes;     // crystals 0 .. crystals-1, then clumps
    int crystals = 0;
    std::vector<double> diameter;    // m, per prototype: crystals tip to tip, clumps their mean projected span
    std::vector<double> ice_volume;  // m³, per prototype
    std::vector<float> discs;        // 4 per prototype: area (m²), normal (prototype space)
    // Dm / D of the crystals: melted diameter over tip-to-tip diameter, by
    // geometric similarity from their mean ice volume.
    double crystal_melted_ratio = 0;
    size_t triangles() const;
};

// Builds (or returns the cached) population. `ctx` may be null (tests).
std::shared_ptr<const FlakePopulation> flake_population(const PopulationSettings& s, const Context* ctx);

}  // namespace snowfx::plugin::flakes
