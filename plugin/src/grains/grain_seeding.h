// Seeding: fill the inside of a signed distance field (a snow mold's level
// set) with grains of one radius.
//
// A jittered cubic lattice of spacing 2.2 r: each site moves by at most 0.1 r
// (so no two grains overlap) in a direction hashed from the seed and the
// site's lattice coordinates, so the result does not depend on the thread
// count or on the region's extent. A grain is kept when it lies wholly inside
// (distance <= -r). The packing fraction is π/6 (2/2.2)³ ≈ 0.39: the grain
// count is about 0.39 V / (4/3 π r³) for a region of volume V much thicker
// than a grain; the loose lattice collapses into a denser random packing
// when the solver lets it settle.
#pragma once

#include "grains/host_collision.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::grains {

constexpr float kSeedSpacing = 2.2f;  // lattice spacing in radii
constexpr float kSeedJitter = 0.1f;   // largest site displacement in radii

// Grains (x, y, z, r) inside `region` within the box [lo, hi], in lattice
// order (z, then y, then x). Throws plugin::InvalidArgument for a bad radius
// or for a region that would need more than max_grains grains.
std::vector<glm::vec4> seed_grains(const HostSdf& region, const glm::vec3& lo, const glm::vec3& hi, float radius,
                                   uint64_t seed, size_t max_grains = 50'000'000);

}  // namespace snowfx::grains
