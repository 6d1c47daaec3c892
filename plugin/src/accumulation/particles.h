// The falling-snow particle pool.
//
// A fixed pool of particles (structure of arrays). A dead particle is born
// (again) at the next step on the emitter (emitter.h: the sky over the grid,
// a point, disc, rectangle or mesh); it lives until it reaches the snow
// surface (then it deposits its snow and dies) or until its lifespan runs out. Motion: gravity with linear drag
// towards the local air velocity, dv/dt = g + (u_air - v)/tau with
// tau = v_terminal / g, integrated exactly over a step (so still air gives the
// terminal speed and the drag is the damping), plus "flurry": an
// Ornstein-Uhlenbeck horizontal velocity jitter of standard deviation `flurry`.
// Each step is cut into substeps no longer than half a cell, and each substep
// segment is tested against the bilinear surface, so fast particles never
// tunnel through it; the hit point is where the segment crosses the surface.
//
// The snow a particle carries is proportional to the time since its previous
// landing (quanta_per_second), so the delivered rate is the emitter's in
// steady state even as the fall gets shorter. Particles born at step 0 start
// aged by the fall they are placed along.
//
// Determinism: particle i's random numbers at step s depend on (seed, i, s)
// only; collisions read the surface as it was at the start of the step (or
// a copy the caller gives) and deposits are integer atomic adds applied
// after all particles moved.
#pragma once

#include "accumulation/emitter.h"
#include "accumulation/heightfield.h"
#include "accumulation/wind.h"

#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

struct ParticleSettings {
    int64_t pool = 100000;
    double terminal_speed = 1.0;  // m/s in still air
    double flurry = 0.15;         // m/s, standard deviation of the horizontal jitter velocity
    double lifespan = 30.0;       // s, maximum; each life draws a lifespan in [0.5, 1] x this
    // Snow a particle carries per second of its cycle (depth quanta on one
    // node): it lands with this times (its age + one step), the time since
    // its previous landing, so the pool delivers the emitter's rate whatever
    // the fall time (a pile growing towards the emitter, deep snow, wind).
    double quanta_per_second = 0;
    double epsilon = 1e-3;        // m, collision tolerance above the surface
    Emitter emitter = Emitter::box({-1, 4, -1}, {1, 5, 1});
    double prewarm_y0 = 0;        // particles born at step 0 start between this height and the emitter
    double birth_ramp = 0.0;      // s; particle i is first born at (i / pool) * birth_ramp
    int max_substeps = 256;
};

struct ParticlePool {
    explicit ParticlePool(size_t n = 0)
        : pos(n), vel(n), age(n, 0.0f), life(n, 0.0f), alive(n, 0), hit(n, 0), hit_xz(n) {}
    size_t size() const { return pos.size(); }
    std::vector<glm::vec3> pos, vel;
    std::vector<float> age, life;
    std::vector<uint8_t> alive, hit;
    std::vector<glm::vec2> hit_xz;
};

struct StepCounters {
    int64_t births = 0, deposits = 0, expired = 0, lost = 0;
    int64_t deposited_quanta = 0, lost_quanta = 0;  // snow landed / carried off the grid
};

class ParticleSystem {
public:
    ParticleSystem(const ParticleSettings& settings, uint64_t seed);
    // Advances every particle by dt (the step starts at time step*dt) and
    // deposits the snow of those that reached the surface: onto the field, or
    // into `queue` (one entry per node) when given, for the caller to settle.
    // `surface`, when given with a queue, is the surface the particles collide
    // with (a copy of the field's top(), e.g. an earlier one): then the step
    // reads nothing of the field but its grid and writes only its hits() and
    // the queue, so the caller may change the field's snow and top() meanwhile.
    StepCounters step(uint64_t step, double dt, const WindField& wind, Heightfield& field,
                      int64_t* queue = nullptr, const std::vector<float>* surface = nullptr);
    const ParticlePool& pool() const { return pool_; }
    ParticlePool& pool() { return pool_; }
    const ParticleSettings& settings() const { return settings_; }
    // The snow particle i lands with after `dt`-long steps (quanta).
    int64_t carried(size_t i, double dt) const {
        return std::llround(settings_.quanta_per_second * (double(pool_.age[i]) + dt));
    }
    uint64_t seed() const { return seed_; }
private:
    void spawn(size_t i, uint64_t step, const WindField& wind);
    ParticleSettings settings_;
    uint64_t seed_;
    ParticlePool pool_;
};

}  // namespace snowfx::plugin::accumulation
