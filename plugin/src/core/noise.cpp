#include "core/noise.h"

#include "core/rng.h"

#include <cmath>

namespace snowfx::plugin::core {
namespace {

uint64_t lattice_hash(int x, int y, int z, uint64_t seed) {
    uint64_t h = mix64(seed ^ 0x5f3759df);
    h = mix64(h ^ static_cast<uint32_t>(x));
    h = mix64(h ^ static_cast<uint32_t>(y));
    return mix64(h ^ static_cast<uint32_t>(z));
}

// Dot product with one of Perlin's 12 edge gradients.
float grad(uint64_t h, float x, float y, float z) {
    switch (h % 12) {
        case 0: return x + y;
        case 1: return -x + y;
        case 2: return x - y;
        case 3: return -x - y;
        case 4: return x + z;
        case 5: return -x + z;
        case 6: return x - z;
        case 7: return -x - z;
        case 8: return y + z;
        case 9: return -y + z;
        case 10: return y - z;
        default: return -y - z;
    }
}

float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
float lerp(float a, float b, float t) { return a + t * (b - a); }

}  // namespace

float perlin(const glm::vec3& p, uint64_t seed) {
    glm::vec3 fl = glm::floor(p);
    int xi = static_cast<int>(fl.x), yi = static_cast<int>(fl.y), zi = static_cast<int>(fl.z);
    glm::vec3 f = p - fl;
    float u = fade(f.x), v = fade(f.y), w = fade(f.z);
    auto g = [&](int dx, int dy, int dz) {
        return grad(lattice_hash(xi + dx, yi + dy, zi + dz, seed), f.x - dx, f.y - dy, f.z - dz);
    };
    float x00 = lerp(g(0, 0, 0), g(1, 0, 0), u), x10 = lerp(g(0, 1, 0), g(1, 1, 0), u);
    float x01 = lerp(g(0, 0, 1), g(1, 0, 1), u), x11 = lerp(g(0, 1, 1), g(1, 1, 1), u);
    return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

float fbm(const glm::vec3& p, uint64_t seed, int octaves, float lacunarity, float gain) {
    float sum = 0, amp = 1, norm = 0, freq = 1;
    for (int o = 0; o < octaves; ++o) {
        sum += amp * perlin(p * freq, mix64(seed + o));
        norm += amp;
        amp *= gain;
        freq *= lacunarity;
    }
    return norm > 0 ? sum / norm : 0.0f;
}

float worley(const glm::vec3& p, uint64_t seed) {
    glm::vec3 fl = glm::floor(p);
    int xi = static_cast<int>(fl.x), yi = static_cast<int>(fl.y), zi = static_cast<int>(fl.z);
    float best = 1e30f;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                uint64_t h = lattice_hash(xi + dx, yi + dy, zi + dz, seed ^ 0xa5a5a5a5ull);
                glm::vec3 feature(float(xi + dx) + float(h & 0xffff) / 65536.0f,
                                  float(yi + dy) + float((h >> 16) & 0xffff) / 65536.0f,
                                  float(zi + dz) + float((h >> 32) & 0xffff) / 65536.0f);
                glm::vec3 d = feature - p;
                best = std::min(best, glm::dot(d, d));
            }
    return std::sqrt(best);
}

}  // namespace snowfx::plugin::core
