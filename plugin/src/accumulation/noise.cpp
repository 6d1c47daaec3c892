#include "accumulation/noise.h"

#include "accumulation/random.h"

#include <cmath>
#include <numeric>

namespace snowfx::plugin::accumulation {

PerlinNoise::PerlinNoise(uint64_t seed) {
    std::array<uint8_t, 256> p;
    std::iota(p.begin(), p.end(), 0);
    // Fisher-Yates with a counter-based stream: the table depends on the seed only.
    for (int i = 255; i > 0; --i) {
        const int j = int(mix64(seed * 0x2545F4914F6CDD1Dull + uint64_t(i)) % uint64_t(i + 1));
        std::swap(p[size_t(i)], p[size_t(j)]);
    }
    for (int i = 0; i < 512; ++i) perm_[size_t(i)] = p[size_t(i & 255)];
}

static inline float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
static inline float lerp(float t, float a, float b) { return a + t * (b - a); }
static inline float grad(int hash, float x, float y, float z) {
    const int h = hash & 15;
    const float u = h < 8 ? x : y;
    const float v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

float PerlinNoise::operator()(float x, float y, float z) const {
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int X = int(fx) & 255, Y = int(fy) & 255, Z = int(fz) & 255;
    x -= fx; y -= fy; z -= fz;
    const float u = fade(x), v = fade(y), w = fade(z);
    const auto& P = perm_;
    const int A = P[size_t(X)] + Y, AA = P[size_t(A)] + Z, AB = P[size_t(A + 1)] + Z;
    const int B = P[size_t(X + 1)] + Y, BA = P[size_t(B)] + Z, BB = P[size_t(B + 1)] + Z;
    return lerp(w,
                lerp(v, lerp(u, grad(P[size_t(AA)], x, y, z), grad(P[size_t(BA)], x - 1, y, z)),
                     lerp(u, grad(P[size_t(AB)], x, y - 1, z), grad(P[size_t(BB)], x - 1, y - 1, z))),
                lerp(v, lerp(u, grad(P[size_t(AA + 1)], x, y, z - 1), grad(P[size_t(BA + 1)], x - 1, y, z - 1)),
                     lerp(u, grad(P[size_t(AB + 1)], x, y - 1, z - 1),
                          grad(P[size_t(BB + 1)], x - 1, y - 1, z - 1))));
}

float PerlinNoise::fbm(float x, float y, float z, int octaves, float gain) const {
    float sum = 0, amplitude = 1, norm = 0, f = 1;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * (*this)(x * f, y * f, z * f);
        norm += amplitude;
        amplitude *= gain;
        f *= 2.0f;
    }
    return norm > 0 ? sum / norm : 0.0f;
}

}  // namespace snowfx::plugin::accumulation
