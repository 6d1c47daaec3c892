// Seeded Perlin gradient noise (Perlin 2002, "Improving Noise") and fBm sums,
// for procedural terrain heights and colours. Deterministic for a seed.
#pragma once

#include <array>
#include <cstdint>

namespace snowfx {

class PerlinNoise {
public:
    explicit PerlinNoise(uint64_t seed);
    // Roughly in [-1, 1], 0 at integer lattice points.
    double noise(double x, double y, double z) const;
    // Sum of `octaves` layers, frequency x lacunarity and amplitude x gain per
    // layer, normalised by the total amplitude (so still roughly in [-1, 1]).
    double fbm(double x, double y, double z, int octaves, double lacunarity = 2.0, double gain = 0.5) const;

private:
    std::array<uint8_t, 512> perm_;
};

}  // namespace snowfx
