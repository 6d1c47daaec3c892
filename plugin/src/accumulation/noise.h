// Perlin gradient noise (Ken Perlin's improved noise, 2002) and fBm sums,
// with a permutation table derived from a seed. Used for the terrain height,
// the terrain colour (a separate octave set, as the seed paper does) and the
// gusts of the wind field.
#pragma once

#include <array>
#include <cstdint>

namespace snowfx::plugin::accumulation {

class PerlinNoise {
public:
    explicit PerlinNoise(uint64_t seed);
    // Noise in about [-1, 1]; zero on the integer lattice.
    float operator()(float x, float y, float z) const;
    // Fractal sum of `octaves` octaves (frequency x2, amplitude x gain each),
    // normalised so the amplitude sum is 1.
    float fbm(float x, float y, float z, int octaves, float gain = 0.5f) const;
private:
    std::array<uint8_t, 512> perm_;
};

}  // namespace snowfx::plugin::accumulation
