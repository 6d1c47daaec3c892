// Seeding: fill the inside of a signed distance field (a snow mold's level
// set) with grains of one radius.
//
// Jittered (stratified) sampling: space is cut into cubic cells of side
// 2.2 r and each cell holds one candidate grain at a uniformly random point
// of the cell, hashed from the seed and the cell's coordinates, so the result
// does not depend on the thread count or on the region's extent. A grain is
// kept when it lies wholly inside (distance <= -r). A lattice's rows and
// columns survive settling (grains drop straight down into the layer below
// and stay in register), so the positions must be random; stratifying keeps
// the count exact and the density even.
//
// Count: one candidate per cell, each uniform in its cell, so the expected
// count is V' / (2.2 r)³ exactly, V' the volume of the region shrunk by r
// (≈ V − S r, S its area): a packing fraction of π/6 (2/2.2)³ ≈ 0.39 of V'.
// The loose fill collapses into a denser random packing when it settles.
//
// Neighbouring candidates may overlap (nothing stops two from landing near
// a shared cell face): GrainSolver::relax_overlaps pushes them apart before
// the simulation starts. The generator first compacts the fill to a settled
// layer's packing and starts its buried grains asleep (grain_start.h).
#pragma once

#include "grains/host_collision.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

constexpr float kSeedSpacing = 2.2f;      // cell side in radii
// π/6 (2 / 2.2)³ ≈ 0.393, the fill's packing fraction
constexpr float kSeedPacking = float(3.14159265358979 / 6 * (2 / 2.2) * (2 / 2.2) * (2 / 2.2));

// Grains (x, y, z, r) inside `region` within the box [lo, hi], in cell
// order (z, then y, then x). Throws plugin::InvalidArgument for a bad radius
// or for a region that would need more than max_grains grains.
std::vector<glm::vec4> seed_grains(const HostSdf& region, const glm::vec3& lo, const glm::vec3& hi, float radius,
                                   uint64_t seed, size_t max_grains = 50'000'000);


}  // namespace snowfx::plugin::grains
