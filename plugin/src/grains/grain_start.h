// Starting a seeded fill at rest where it can stand.
//
// The jittered fill (grain_seeding.h) has a packing fraction of 0.39, far
// looser than a settled layer's, so left as it is every grain falls at the
// first substeps (on the 30k dragon 82 % of the grains move by more than
// 0.05 r at substep 2, a quarter of them touching nothing), and none may
// sleep before its sleep_time (120 substeps at the defaults) has passed:
// the whole layer is in the solve until then. Instead:
//
// compact_seeds moves each grain straight down its vertical column of the
// region (the span of the region above and below it, found by sphere
// tracing the region's distance) so the column's grains fill only its lowest
// kSeedPacking / packing: the same grains, the same mass per column, at a
// settled layer's packing, standing on the column's floor. The caller then
// relaxes the overlaps this makes (GrainSolver::relax_overlaps, which leaves
// every grain at rest: no correction becomes velocity).
//
// start_buried_asleep then puts to sleep the grains at least `depth` below
// their column's compacted surface, over a floor that is the host's face
// (within a radius of the region's boundary below them) no steeper than
// `max_slope`. Such a grain
// would only sit out its sleep_time under a column its face holds; asleep
// it costs nothing until something moving wakes it (pbd_active_set.cpp's
// wake rule: a grain above it that moves by the sleep rule's measure, or
// loads it by more than a resting grain does).
#pragma once

#include "grains/grain_seeding.h"
#include "grains/pbd_solver.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

// The generator's start: compacted to a random loose packing of spheres
// (0.55, Onoda & Liniger 1990, PRL 64, 2727); asleep 3 r or more under the
// surface, on faces up to 30°, where a seeded 10 r layer of the granular
// preset holds (docs/grains.md, "Layers on slopes": 96–98 % of its grains
// creep less than 2 r at 30°, none hold at 50°).
constexpr float kStartPacking = 0.55f;
constexpr float kBuriedDepth = 3.0f;                        // radii
constexpr float kBuriedSlope = 30.0f * 3.14159265f / 180;  // rad

// `up` (a unit vector, against gravity; the generator's is +y) sets what
// "vertical" means: every height below is along it.
constexpr glm::vec3 kUp{0.0f, 1.0f, 0.0f};

struct SeedColumn {
    float floor = 0, top = 0;  // m, heights along up: the region's boundary straight below and above the grain
    float floor_slope = 0;     // rad from horizontal: the host's face at the floor (π: the floor is not the host)
    bool closed = false;       // both ends found (false: the grain is left where it was)
};

// The column of `region` through p (p inside); radius sets the trace's step
// and how near the floor the host must be (host null: no floor holds).
SeedColumn seed_column(const HostSdf& region, const HostSdf* host, const glm::vec3& p, float radius,
                       const glm::vec3& up = kUp);

// How compaction scales a column's fill: kSeedPacking / packing, within [0, 1]
// (a packing below the seeds' own leaves them where they are).
float compaction_factor(float packing);

// The compacted column's surface (height along up): its highest centre, the
// fill's span [floor + r, top - r] scaled by kSeedPacking / packing, plus r.
float compacted_top(const SeedColumn& column, float radius, float packing);

// Moves the grains (x, y, z, r) down their columns to `packing`
// (kSeedPacking < packing); returns each grain's column (found before the
// move). Deterministic whatever the thread count (one grain per task).
std::vector<SeedColumn> compact_seeds(const HostSdf& region, const HostSdf* host, std::vector<glm::vec4>& grains,
                                      float packing, const glm::vec3& up = kUp);

// 1 for each grain at `positions` (after compact_seeds and the relaxation)
// at least depth_radii of its radius under its column's compacted surface,
// on a floor no steeper than max_slope (rad).
std::vector<uint8_t> buried_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec3>& positions,
                                  const std::vector<float>& radii, float packing, float depth_radii, float max_slope,
                                  const glm::vec3& up = kUp);

struct StartAtRest {
    size_t asleep = 0;    // buried: asleep from the start
    size_t credited = 0;  // above them on a face that holds: awake with a full sleep clock
};

// The generator's start. The solver holds the compacted seeds, in the
// columns' order, relaxed. Puts the grains that buried_seeds marks to sleep
// where they are; with credit_top, every other grain whose column stands on
// a face no steeper than max_slope starts awake with its sleep clock full
// and its ball where it rests: it falls asleep at the end of its first
// substep if the solver finds it in contact and inside its ball then, and
// has to wait out the sleep time like any other grain if not.
StartAtRest start_at_rest(GrainSolver& solver, const std::vector<SeedColumn>& columns, float packing,
                          float depth_radii, float max_slope, bool credit_top = true, const glm::vec3& up = kUp);

// start_at_rest without the credit: the buried grains asleep; returns how many.
size_t start_buried_asleep(GrainSolver& solver, const std::vector<SeedColumn>& columns, float packing,
                           float depth_radii, float max_slope, const glm::vec3& up = kUp);

}  // namespace snowfx::plugin::grains
