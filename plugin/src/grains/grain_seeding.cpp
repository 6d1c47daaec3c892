// Jittered (stratified) seeding (see grain_seeding.h).
#include "grains/grain_seeding.h"

#include "abi/generator.h"
#include "snowfx/common/hash.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>

namespace snowfx::plugin::grains {
namespace {

using common::mix64;
using common::unit_float;

}  // namespace

std::vector<glm::vec4> seed_grains(const HostSdf& region, const glm::vec3& lo, const glm::vec3& hi, float radius,
                                   uint64_t seed, size_t max_grains) {
    if (!std::isfinite(radius) || radius <= 0) {
        std::ostringstream s;
        s << "grain_radius: expected a finite number > 0 (m), got " << radius;
        throw plugin::InvalidArgument(s.str());
    }
    const float spacing = kSeedSpacing * radius;
    // Cells of the global grid k * spacing, so a cell's sample does not
    // depend on the box.
    glm::ivec3 first(glm::floor(lo / spacing)), last(glm::floor(hi / spacing));
    glm::dvec3 extent = glm::dvec3(glm::max(last - first + 1, glm::ivec3(0)));
    if (extent.x * extent.y * extent.z > double(max_grains) * 8.0) {
        std::ostringstream s;
        s << "grain_radius: " << radius << " m would need more than " << max_grains
          << " grains for this mold; use a larger radius";
        throw plugin::InvalidArgument(s.str());
    }
    const int nz = std::max(0, last.z - first.z + 1);
    std::vector<std::vector<glm::vec4>> slabs(static_cast<size_t>(nz));
    tbb::parallel_for(0, nz, [&](int kz) {
        int z = first.z + kz;
        auto& out = slabs[static_cast<size_t>(kz)];
        for (int y = first.y; y <= last.y; ++y)
            for (int x = first.x; x <= last.x; ++x) {
                uint64_t h = mix64(seed ^ mix64(uint64_t(uint32_t(x)) | uint64_t(uint32_t(y)) << 32) ^
                                   mix64(uint64_t(uint32_t(z)) + 0x51ed27ull));
                // A uniform point of the cell.
                glm::vec3 u(unit_float(mix64(h)), unit_float(mix64(h + 1)), unit_float(mix64(h + 2)));
                glm::vec3 p = (glm::vec3(x, y, z) + u) * spacing;
                if (region.distance(p) <= -radius) out.emplace_back(p, radius);
            }
    });
    size_t total = 0;
    for (auto& s : slabs) total += s.size();
    if (total > max_grains) {
        std::ostringstream s;
        s << "grain_radius: " << radius << " m gives " << total << " grains, more than the limit " << max_grains;
        throw plugin::InvalidArgument(s.str());
    }
    std::vector<glm::vec4> grains;
    grains.reserve(total);
    for (auto& s : slabs) grains.insert(grains.end(), s.begin(), s.end());
    return grains;
}

}  // namespace snowfx::plugin::grains
