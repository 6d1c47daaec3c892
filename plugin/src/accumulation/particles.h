// The falling-snow particle pool.
//
// A fixed pool of particles (structure of arrays). A dead particle is born
// (again) at the next step in the spawn volume above the scene, at a random
// x-z; it lives until it reaches the snow surface (then it deposits its snow
// and dies) or until its lifespan runs out. Motion: gravity with linear drag
// towards the local air velocity, dv/dt = g + (u_air - v)/tau with
// tau = v_terminal / g, integrated exactly over a step (so still air gives the
// terminal speed and the drag is the damping), plus "flurry": an
// Ornstein-Uhlenbeck horizontal velocity jitter of standard deviation `flurry`.
// Each step is cut into substeps no longer than half a cell, and each substep
// segment is tested against the bilinear surface, so fast particles never
// tunnel through it; the hit point is where the segment crosses the surface.
//
// Determinism: particle i's random numbers at step s depend on (seed, i, s)
// only; collisions read the surface as it was at the start of the step and
// deposits are integer atomic adds applied after all particles moved.
#pragma once

#include "accumulation/heightfield.h"
#include "accumulation/wind.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::accumulation {

struct ParticleSettings {
    int64_t pool = 100000;
    double terminal_speed = 1.0;  // m/s in still air
    double flurry = 0.15;         // m/s, standard deviation of the horizontal jitter velocity
    double lifespan = 30.0;       // s, maximum; each life draws a lifespan in [0.5, 1] x this
    int64_t deposit_quanta = 0;   // snow carried by one particle (depth quanta on one node)
    double epsilon = 1e-3;        // m, collision tolerance above the surface
    double spawn_x0 = -1, spawn_x1 = 1, spawn_z0 = -1, spawn_z1 = 1;
    double spawn_y0 = 4, spawn_y1 = 5;  // respawn height range
    double prewarm_y0 = 0;        // particles born at step 0 fill [prewarm_y0, spawn_y1] ...
    // ... over the grid shifted upwind by the drift of their remaining fall
    // (to `ground_mean`), so the wind spreads the first snow evenly too.
    double grid_x0 = -1, grid_x1 = 1, grid_z0 = -1, grid_z1 = 1, ground_mean = 0;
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
};

class ParticleSystem {
public:
    ParticleSystem(const ParticleSettings& settings, uint64_t seed);
    // Advances every particle by dt (the step starts at time step*dt) and
    // deposits the snow of those that reached the surface.
    StepCounters step(uint64_t step, double dt, const WindField& wind, Heightfield& field);
    const ParticlePool& pool() const { return pool_; }
    ParticlePool& pool() { return pool_; }
    const ParticleSettings& settings() const { return settings_; }
    uint64_t seed() const { return seed_; }
private:
    void spawn(size_t i, uint64_t step, const WindField& wind);
    ParticleSettings settings_;
    uint64_t seed_;
    ParticlePool pool_;
};

}  // namespace snowfx::accumulation
