// The live particles of the accumulation simulation drawn as snowflakes: the
// same procedural prototypes as the snowfall generator (flakes/flake_population.h,
// smaller ones), each particle an instance moving by its velocity over the
// shutter (two motion samples, so it streaks), with a particle-medium record
// (ABI 1.1) so the host may draw the far ones as discs.
//
// Particle i (by pool index, whatever its life) is a single crystal with
// probability 0.3 — falling flat at a random azimuth, rocking a little — or
// an aggregate at a uniform random orientation tumbling about a random axis
// at up to 60°/s; its largest dimension is 2·radius·(0.7 … 1.3).
#pragma once

#include "abi/generator.h"
#include "accumulation/particles.h"

namespace snowfx::plugin::accumulation {

struct ParticleFlakeSettings {
    double radius = 0.006;       // m, half the mean flake size
    double shutter = 1.0 / 48;   // s
    uint64_t seed = 0;
    float disc_pixels = 3;       // LOD hint (no medium: the particles are not uniform)
};

// Appends the prototypes, the instances "falling_snow" and their medium record to `out`.
void append_particle_flakes(const ParticlePool& pool, const ParticleFlakeSettings& s, const plugin::Context* ctx,
                            plugin::Output& out);

}  // namespace snowfx::plugin::accumulation
