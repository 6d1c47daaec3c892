#include "core/noise.h"

#include "core/rng.h"

#include <cmath>

namespace snowfx::plugin::core {
namespace {

uint64_t lattice_hash(int x, int y, int z, uint64_t seed) {
    uint64_t h = common::mix64(seed ^ 0x5f3759df);
    h = common::mix64(h ^ static_cast<uint32_t>(x));
    h = common::mix64(h ^ static_cast<uint32_t>(y));
    return common::mix64(h ^ static_cast<uint32_t>(z));
}

}  // namespace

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
