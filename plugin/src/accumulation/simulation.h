// The accumulation simulation: particles falling on a heightfield, deposits,
// and the stabilisation passes (angle-of-repose relaxation and wind drift)
// every few steps. Fixed time step, simulated forward from step 0, so frame N
// (time N / fps) is the same whichever frames were computed before.
#pragma once

#include "accumulation/drift.h"
#include "accumulation/heightfield.h"
#include "accumulation/particles.h"
#include "accumulation/repose.h"
#include "accumulation/wind.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>

namespace snowfx::accumulation {

struct SimulationSettings {
    int64_t pool = 100000;
    double terminal_speed = 1.0;     // m/s
    double flurry = 0.15;            // m/s
    double lifespan = 30.0;          // s
    double birth_ramp = 0.0;         // s
    double epsilon = 1e-3;           // m
    double spawn_height = 3.0;       // m above the highest ground
    double spawn_depth = 1.0;        // m, thickness of the spawn volume
    double accumulation_rate = 0.04; // m/s of flat-ground depth (steady state, approximate)
    double hits_to_white = 4.0;      // particle hits that turn a node fully white
    WindSettings wind;
    bool stabilisation = true;       // repose relaxation (and wind drift when wind is on)
    ReposeSettings repose;
    int stabilise_every = 4;         // steps between stabilisation passes
    int repose_sweeps = 2;           // Jacobi sweeps per pass
    DriftSettings drift;             // direction is taken from `wind`
    int drift_sweeps = 1;
    double time_step = 1.0 / 48.0;   // s, fixed simulation step (dt)
};

// Throws snowfx::plugin::InvalidArgument naming the first bad parameter.
void validate(const SimulationSettings& settings);

struct SimulationTotals {
    int64_t births = 0, deposits = 0, expired = 0, lost = 0;
    int64_t deposited_quanta = 0;  // snow that reached the heightfield
};

class Simulation {
public:
    // `ground` is the terrain (its snow is normally empty).
    Simulation(const SimulationSettings& settings, Heightfield ground, uint64_t seed);
    double dt() const { return settings_.time_step; }
    uint64_t steps_done() const { return steps_; }
    // Steps that simulate up to time frame / fps (frame >= 0).
    uint64_t steps_for_frame(int frame, double fps) const {
        return uint64_t(std::llround(double(frame) / (fps * settings_.time_step)));
    }
    void step();
    // Steps until steps_done() == target (must not be behind); `poll` runs
    // between steps (cancellation, progress).
    void advance_to(uint64_t target, const std::function<void(uint64_t)>& poll = {});
    // One stabilisation pass (what step() runs every `stabilise_every` steps).
    void stabilise();

    const Heightfield& field() const { return field_; }
    Heightfield& field() { return field_; }
    const ParticleSystem& particles() const { return particles_; }
    const SimulationTotals& totals() const { return totals_; }
    const SimulationSettings& settings() const { return settings_; }
    double particle_volume() const;  // m^3 of snow per deposit

private:
    SimulationSettings settings_;
    uint64_t seed_;
    Heightfield field_;
    WindField wind_;
    ParticleSystem particles_;
    ReposeSolver repose_;
    DriftSolver drift_;
    uint64_t steps_ = 0;
    SimulationTotals totals_;
};

// The particle settings a simulation derives from its settings and ground
// (spawn volume upwind of the grid, snow per particle from the rate).
ParticleSettings derive_particle_settings(const SimulationSettings& settings, const Heightfield& ground);

}  // namespace snowfx::accumulation
