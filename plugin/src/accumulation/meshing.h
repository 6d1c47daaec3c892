// Turning the simulation state into generator outputs: the snow as a closed
// mesh (top surface, bottom at the ground, side walls; per-vertex
// "snow_depth" and "whiteness"), the terrain with its per-vertex "color", and
// the live particles as small spheres.
#pragma once

#include "abi/generator.h"
#include "accumulation/heightfield.h"
#include "accumulation/particles.h"

#include <glm/glm.hpp>
#include <vector>

namespace snowfx::plugin::accumulation {

// `bias` (m) sinks the snow mesh into the ground so bare ground (depth below
// bias) shows the terrain instead of a coincident snow surface. The mesh is
// watertight: top and bottom grids share their border vertices with the walls.
plugin::OutMesh snow_mesh(const Heightfield& field, double bias, double hits_to_white);
// The terrain surface; its colour whitens with the hits (4 hits = white by default).
plugin::OutMesh terrain_mesh(const Heightfield& field, const std::vector<glm::vec3>& colors, double hits_to_white);
// Live particles; radius jitters per particle and step (the seed's trick for
// tumbling flakes), deterministically.
plugin::OutPoints particle_points(const ParticlePool& pool, double radius, uint64_t seed, uint64_t step);

}  // namespace snowfx::plugin::accumulation
