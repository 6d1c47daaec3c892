// Falling snow particles in closed form: a particle's state at time t is a
// function of (seed, id, t) only, so any frame computed alone equals the same
// frame of a full run, in any order, on any number of threads.
//
// Motion (docs/snowfall.md, with its sources): linear drag towards the
// air velocity with time constant τ = v_t / g, so the terminal fall speed is
// v_t and the flake follows the wind:  dv/dt = (w(t) − v)/τ − g·ŷ.
// The air is a uniform wind plus a sinusoidal gust along it,
//   w(t) = wind + gust·sin(2π t / gust_period)·ŵ,
// and each particle moves on the steady-state solution (spawned at terminal
// velocity): v = wind − v_t·ŷ + gust/√(1+(Ωτ)²)·sin(Ωt − atan(Ωτ))·ŵ, i.e. small
// (fast-falling) flakes follow gusts closely, heavy ones lag and damp them.
// Flutter: a horizontal zig-zag of amplitude flutter_amplitude at about
// flutter_frequency (±30 % per particle), with the plate rocking by up to
// `tilt` about the axis perpendicular to the zig-zag; tumbling: a rotation
// about a random axis at up to tumble_rate. Plates fall flat: the prototype's
// z axis (flake normal) is world +Y when not rocking or tumbling.
//
// Physical mode (SnowfallSettings::physics set, snowfall_physics.h): each
// particle's kind, size and terminal speed are drawn from the snowfall of the
// given rate. Single crystals fall flat (prototype z → +Y) at a random
// azimuth, rocking by up to `tilt` with their zig-zag and spinning slowly
// about the vertical (at up to tumble_rate / 4); aggregates tumble: a uniform
// random orientation turning about a random axis at up to tumble_rate, so
// their orientations stay uniform at any time. Crystals use the first
// crystal_prototypes prototypes (uniformly); a clump uses the aggregate
// prototype nearest its size (in log), scaled to its drawn diameter.
// Uniform mode (no physics): speeds uniform in fall_speed_min..max, scales in
// scale_min..max of the prototype, every particle tumbling (the original model).
//
// Count mode: `count` particles in the box, periodic (leaving one face they
// re-enter the opposite one; both motion samples are unwrapped together so
// streaks never jump). Rate mode: `rate` particles per second born on the
// top face from t = −preroll, each living until it falls below the box floor.
#pragma once

#include <glm/glm.hpp>

#include "snowfall/snowfall_physics.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace snowfx::plugin::core { class Rng; }

namespace snowfx::plugin::snowfall {

struct SnowfallSettings {
    glm::dvec3 box_min{-2, 0, -2}, box_max{2, 4, 2};  // m
    bool rate_mode = false;
    int64_t count = 100000;
    double rate = 20000;       // particles / s (rate mode)
    double preroll = -1;       // s before t = 0 the snowfall starts (rate mode); < 0: box height / slowest fall speed
    double fall_speed_min = 0.3, fall_speed_max = 0.5;  // terminal velocity range, m/s
    glm::dvec3 wind{0, 0, 0};  // m/s
    double gust = 0;           // m/s amplitude along the wind (or +x without wind)
    double gust_period = 4;    // s
    double flutter_amplitude = 0.01;  // m
    double flutter_frequency = 1.0;   // Hz
    double tilt = 20;          // deg, rocking amplitude
    double tumble_rate = 30;   // deg/s, maximum
    double scale_min = 0.2, scale_max = 0.4;  // of the prototype size
    uint32_t prototype_count = 1;
    uint64_t seed = 0;
    // Physical mode: the snowfall, and the prototypes' layout and sizes.
    std::shared_ptr<const SnowfallPhysics> physics;  // null: uniform mode
    uint32_t crystal_prototypes = 1;                 // prototypes [0, this) are crystals, the rest clumps
    std::vector<double> prototype_diameter;          // m, per prototype
};
void validate(const SnowfallSettings& s);  // throws InvalidArgument naming the parameter

// The per-particle constants drawn from (seed, id).
struct Particle {
    uint64_t id = 0;
    glm::dvec3 start;          // position at t = birth
    double birth = 0;          // s (0 in count mode)
    double fall_speed = 0;     // v_t, m/s
    double flutter_phase = 0, flutter_frequency = 0, flutter_angle = 0;  // rad, Hz, rad
    glm::dvec3 tumble_axis{0, 1, 0};
    double tumble_rate = 0, tumble_phase = 0;  // rad/s, rad
    double scale = 1;
    uint32_t prototype = 0;
    FlakeKind kind = FlakeKind::Crystal;  // physical mode
    double diameter = 0;                  // m, largest dimension (physical mode; 0 otherwise)
    glm::dmat3 base{1.0};                 // physical mode: orientation before rocking and tumbling
};

struct ParticleState {
    glm::dvec3 position, velocity;
    glm::dmat3 rotation;  // prototype space → world, without the scale
};

class SnowfallMotion {
public:
    explicit SnowfallMotion(const SnowfallSettings& s);
    const SnowfallSettings& settings() const { return s_; }
    Particle particle(uint64_t id) const;
    // Unwrapped state (count mode: not yet folded into the box).
    ParticleState state(const Particle& p, double t) const;
    // Ids alive at time t (count mode: all; rate mode: born ≤ t, not yet below the floor).
    // `poll` (may be empty) is called every 65536 candidates: it throws to stop.
    std::vector<uint64_t> alive(double t, const std::function<void()>& poll = {}) const;
    // How many ids alive() examines at time t: an upper bound on its result.
    double candidates(double t) const;
    // Count mode: the periodic image offset that brings `position` into the box.
    glm::dvec3 wrap_offset(const glm::dvec3& position) const;
    bool alive_at(const Particle& p, double t) const;

private:
    Particle physical_particle(Particle p, core::Rng& rng) const;
    SnowfallSettings s_;
    glm::dvec3 gust_dir_;
};

}  // namespace snowfx::plugin::snowfall
