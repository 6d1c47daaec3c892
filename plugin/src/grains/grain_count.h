// The grain radius that makes a requested number of grains in a region.
//
// The lattice seeds one candidate per (2.2 r)³ (grain_seeding.h), so the
// region's volume gives a radius for N seeds; but the generator then drops
// the seeds the preset cannot hold (seed_hold.h), a share that depends on
// the host's faces under the snow (on the dragon at 0.7 mm, 44 % with the
// cover's full deposit up to 37°). So the radius is found by seeding: seed
// at the volume's radius, count what the hold rule keeps (made), scale the
// radius by (made / target)^(1/3) (the count goes as r^-3 at a fixed held
// share) and seed again, until made is within `tolerance` of the target.
// The held share changes little with the radius, so one or two corrections
// suffice; each pass costs one seeding (about 5 s at 1M grains).
#pragma once

#include "grains/host_collision.h"
#include "grains/seed_hold.h"

#include <glm/glm.hpp>
#include <cstddef>
#include <cstdint>

namespace snowfx::plugin::grains {

struct GrainCount {
    float radius = 0;   // m
    size_t seeded = 0;  // the lattice's seeds at that radius
    size_t made = 0;    // those the hold rule keeps (all without a rule)
    int passes = 0;     // seedings it took
};

// The radius whose seeds in `region` (box [lo, hi], `seed`) number `target`
// once compacted to `packing` over `host` and held at `angles` (no rule when
// angles is null or host is null), within `tolerance` (a fraction) or after
// max_passes seedings (then the last pass's). volume_m3: the region's, for
// the first guess.
GrainCount radius_for_grains(const HostSdf& region, const HostSdf* host, const glm::vec3& lo, const glm::vec3& hi,
                             double volume_m3, double target, uint64_t seed, const HoldAngles* angles, float packing,
                             const glm::vec3& up = kUp, double tolerance = 0.02, int max_passes = 4);

// The volume formula alone (one candidate per (2.2 r)³ of volume_m3): every
// seed counted, none dropped.
float radius_for_seeds(double volume_m3, double target);

}  // namespace snowfx::plugin::grains
