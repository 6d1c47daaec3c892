// The ground under the snow: either Perlin fBm hills (with a separate octave
// set for the colour, so colour does not follow altitude, as in the seed
// paper) or scene meshes rasterised into the heightfield from above.
#pragma once

#include "accumulation/heightfield.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

struct TerrainSettings {
    double size = 20.0;          // m, square extent centred on the origin
    int resolution = 256;        // nodes along each side
    double height = 2.0;         // m, peak-to-valley scale of the hills
    double frequency = 0.12;     // 1/m, base frequency of the height noise
    int octaves = 5;
    double color_frequency = 0.3;  // 1/m
    int color_octaves = 3;
    glm::dvec3 color_low{0.10, 0.13, 0.06};   // linear Rec.709
    glm::dvec3 color_high{0.22, 0.18, 0.11};
};

// Ground heights from fBm; the snow is empty.
Heightfield make_perlin_terrain(const TerrainSettings& settings, uint64_t seed);
// Per-node terrain colour from the colour octave set.
std::vector<glm::vec3> terrain_colors(const TerrainSettings& settings, const Heightfield& field, uint64_t seed);

struct MeshView {
    const std::vector<glm::vec3>* positions;
    const std::vector<uint32_t>* indices;
};
// Rasterises triangles into a grid covering their x-z bounds (plus `margin`),
// `resolution` nodes along the longer side: each node takes the highest
// surface straight above it (what a downward ray would hit first). Nodes no
// triangle covers get the lowest height of the meshes.
Heightfield rasterise_meshes(const std::vector<MeshView>& meshes, int resolution, double margin);

}  // namespace snowfx::plugin::accumulation
