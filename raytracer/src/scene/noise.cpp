#include "scene/noise.h"

#include "snowfx/common/rng.h"

#include <cmath>
#include <numeric>

namespace snowfx {

namespace {
double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerp(double t, double a, double b) { return a + t * (b - a); }
double grad(int hash, double x, double y, double z) {
    int h = hash & 15;
    double u = h < 8 ? x : y;
    double v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}
}  // namespace

PerlinNoise::PerlinNoise(uint64_t seed) {
    std::array<uint8_t, 256> p;
    std::iota(p.begin(), p.end(), 0);
    common::SplitMix64 rng(seed);
    for (int i = 255; i > 0; --i) {  // Fisher-Yates with our own generator: portable
        int j = int(rng.next_u64() % uint64_t(i + 1));
        std::swap(p[size_t(i)], p[size_t(j)]);
    }
    for (size_t i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

double PerlinNoise::noise(double x, double y, double z) const {
    double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    int X = int(int64_t(fx) & 255), Y = int(int64_t(fy) & 255), Z = int(int64_t(fz) & 255);
    x -= fx, y -= fy, z -= fz;
    double u = fade(x), v = fade(y), w = fade(z);
    const auto& P = perm_;
    int A = P[X] + Y, AA = P[A] + Z, AB = P[A + 1] + Z;
    int B = P[X + 1] + Y, BA = P[B] + Z, BB = P[B + 1] + Z;
    return lerp(w,
                lerp(v, lerp(u, grad(P[AA], x, y, z), grad(P[BA], x - 1, y, z)),
                     lerp(u, grad(P[AB], x, y - 1, z), grad(P[BB], x - 1, y - 1, z))),
                lerp(v, lerp(u, grad(P[AA + 1], x, y, z - 1), grad(P[BA + 1], x - 1, y, z - 1)),
                     lerp(u, grad(P[AB + 1], x, y - 1, z - 1), grad(P[BB + 1], x - 1, y - 1, z - 1))));
}

double PerlinNoise::fbm(double x, double y, double z, int octaves, double lacunarity, double gain) const {
    double sum = 0, amp = 1, norm = 0, f = 1;
    for (int o = 0; o < octaves; ++o) {
        // Offset each octave so lattice zeros do not line up.
        sum += amp * noise(x * f + 17.3 * o, y * f + 5.1 * o, z * f + 31.7 * o);
        norm += amp;
        amp *= gain;
        f *= lacunarity;
    }
    return norm > 0 ? sum / norm : 0;
}

}  // namespace snowfx
