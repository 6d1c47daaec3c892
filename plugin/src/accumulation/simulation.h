// The accumulation simulation: particles falling on a heightfield, deposits,
// and stabilisation: every step's deposits are settled at the angle of repose
// exactly (repose.h), so no slope is ever steeper than the angle between
// steps, and with wind a drift pass every few steps (followed by an exact
// repose pass). Fixed time step, simulated forward from step 0, so frame N
// (time N / fps) is the same whichever frames were computed before.
//
// With stabilisation on, the particles of a step collide with the surface as
// it was before the previous step's deposits were settled (one step, dt,
// earlier; the first two steps see the starting surface). So settling step
// n's deposits (serial, see repose.h) runs beside step n + 1's particles
// (parallel): it only changes the snow the particles do not read. The lag is
// a fixed rule, not a race, so the result is the same on any thread count and
// whether the frames are computed one by one or at once; step() and
// advance_to() return with everything settled.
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
#include <vector>

namespace snowfx::plugin::accumulation {

// Where the snow comes from (emitter.h). The sky covers the grid (shifted
// upwind by the mean drift of a fall) between spawn_height and spawn_height +
// spawn_depth above the highest ground and delivers accumulation_rate m/s of
// flat depth over the grid; the other shapes deliver `rate` m^3 of lying
// snow per second (steady state).
struct EmitterSettings {
    enum class Shape { sky, point, disc, rectangle, mesh };
    Shape shape = Shape::sky;
    glm::dvec3 position{0.0, 3.0, 0.0};  // point, disc, rectangle: centre; y is the height
    double radius = 0.1;                  // disc, m
    glm::dvec2 size{1.0, 1.0};            // rectangle sides along x and z, m
    std::vector<glm::dvec3> triangles;    // mesh: world-space triangles
    double rate = 0.01;                   // m^3/s of lying snow (all shapes but the sky)
};

struct SimulationSettings {
    int64_t pool = 100000;
    double terminal_speed = 1.0;     // m/s
    double flurry = 0.15;            // m/s
    double lifespan = 30.0;          // s
    double birth_ramp = 0.0;         // s
    double epsilon = 1e-3;           // m
    double spawn_height = 3.0;       // m above the highest ground
    double spawn_depth = 1.0;        // m, thickness of the spawn volume
    double accumulation_rate = 0.04; // m/s of flat-ground depth (sky; steady state, approximate)
    EmitterSettings emitter;
    double hits_to_white = 4.0;      // particle hits that turn a node fully white
    WindSettings wind;
    bool stabilisation = true;       // exact repose every step (and wind drift when wind is on)
    ReposeSettings repose;
    int drift_every = 4;             // steps between wind-drift passes
    DriftSettings drift;             // direction is taken from `wind`
    int drift_sweeps = 1;
    double time_step = 1.0 / 48.0;   // s, fixed simulation step (dt)
};

// Throws snowfx::plugin::InvalidArgument naming the first bad parameter.
void validate(const SimulationSettings& settings);

struct SimulationTotals {
    int64_t births = 0, deposits = 0, expired = 0, lost = 0;
    int64_t deposited_quanta = 0;  // snow that reached the heightfield
    int64_t lost_quanta = 0;       // snow carried by particles that left the grid
    int64_t outflow_quanta = 0;    // snow that slid over an open border since
    // (so snow on the field + outflow = deposited, exactly)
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
    void step() { advance_to(steps_ + 1); }
    // Steps until steps_done() == target (must not be behind); `poll` runs
    // between steps (cancellation, progress; the field may be mid-settling
    // then, so poll must not read it).
    void advance_to(uint64_t target, const std::function<void(uint64_t)>& poll = {});
    // One stabilisation pass: wind drift (when the wind is on), then an exact
    // repose pass; step() runs it every `drift_every` steps when the wind is on.
    void stabilise();

    const Heightfield& field() const { return field_; }
    Heightfield& field() { return field_; }
    const ParticleSystem& particles() const { return particles_; }
    const SimulationTotals& totals() const { return totals_; }
    const SimulationSettings& settings() const { return settings_; }
    double quanta_volume(int64_t quanta) const { return double(quanta) * Heightfield::kQuantum * field_.cell_area(); }

private:
    void move_particles();  // one step's particles (settling the previous step's deposits meanwhile)
    void settle();          // settles the last step's deposits (and its drift pass when due)
    void settle_now();
    SimulationSettings settings_;
    uint64_t seed_;
    Heightfield field_;
    WindField wind_;
    ParticleSystem particles_;
    ReposeSolver repose_;
    DriftSolver drift_;
    uint64_t steps_ = 0;
    SimulationTotals totals_;
    std::vector<float> surface_;  // what the next step's particles collide with
    std::vector<int64_t> inbox_;  // the deposits of the step in flight
    bool settled_ = true;         // false: the last step's deposits wait in repose_'s queue
    bool drift_due_ = false;      // and a drift pass follows them
};

// The particle settings a simulation derives from its settings and ground
// (the emitter; the snow a particle carries per second from the rate).
// Throws InvalidArgument when an emitter is not above the ground under it.
ParticleSettings derive_particle_settings(const SimulationSettings& settings, const Heightfield& ground);

}  // namespace snowfx::plugin::accumulation
