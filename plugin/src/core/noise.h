// Worley cellular noise, seeded and stateless (safe from any thread). Perlin
// noise and its fBm are shared with the renderer: snowfx/common/perlin.h.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::plugin::core {

// Worley (cellular) noise: distance from p to the nearest feature point (one
// per unit cell), in cell units; 0 at a feature point, about 0.5 on average.
float worley(const glm::vec3& p, uint64_t seed);

}  // namespace snowfx::plugin::core
