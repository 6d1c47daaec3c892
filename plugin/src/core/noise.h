// Procedural noise, seeded and stateless (safe from any thread):
// Perlin gradient noise, its fractal sum (fBm) and Worley cellular noise.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::plugin::core {

// Improved Perlin noise (lattice gradients hashed from the seed), about [-1, 1].
float perlin(const glm::vec3& p, uint64_t seed);

// Fractional Brownian motion: sum of `octaves` Perlin octaves, each at
// `lacunarity` times the frequency and `gain` times the amplitude of the
// previous, normalised so the result stays about [-1, 1].
float fbm(const glm::vec3& p, uint64_t seed, int octaves = 4, float lacunarity = 2.0f, float gain = 0.5f);

// Worley (cellular) noise: distance from p to the nearest feature point (one
// per unit cell), in cell units; 0 at a feature point, about 0.5 on average.
float worley(const glm::vec3& p, uint64_t seed);

}  // namespace snowfx::plugin::core
