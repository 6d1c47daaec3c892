#include "accumulation/simulation.h"

#include "abi/generator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace snowfx::accumulation {
namespace {

template <class T>
void require(bool ok, const char* name, const char* expected, T value) {
    if (ok) return;
    std::ostringstream s;
    s << name << ": expected " << expected << ", got " << value;
    throw plugin::InvalidArgument(s.str());
}

}  // namespace

void validate(const SimulationSettings& s) {
    require(s.pool > 0 && s.pool <= (int64_t(1) << 31), "pool", "a particle count in 1..2^31", s.pool);
    require(std::isfinite(s.terminal_speed) && s.terminal_speed > 0, "terminal_speed", "> 0 m/s", s.terminal_speed);
    require(std::isfinite(s.flurry) && s.flurry >= 0, "flurry", ">= 0 m/s", s.flurry);
    require(std::isfinite(s.lifespan) && s.lifespan > 0, "lifespan", "> 0 s", s.lifespan);
    require(std::isfinite(s.birth_ramp) && s.birth_ramp >= 0, "birth_ramp", ">= 0 s", s.birth_ramp);
    require(std::isfinite(s.epsilon) && s.epsilon >= 0, "epsilon", ">= 0 m", s.epsilon);
    require(std::isfinite(s.spawn_height) && s.spawn_height > 0, "spawn_height", "> 0 m", s.spawn_height);
    require(std::isfinite(s.spawn_depth) && s.spawn_depth >= 0, "spawn_depth", ">= 0 m", s.spawn_depth);
    require(std::isfinite(s.accumulation_rate) && s.accumulation_rate >= 0, "accumulation_rate", ">= 0 m/s",
            s.accumulation_rate);
    require(std::isfinite(s.hits_to_white) && s.hits_to_white >= 0, "hits_to_white", ">= 0", s.hits_to_white);
    require(std::isfinite(s.wind.direction.x) && std::isfinite(s.wind.direction.y), "wind_direction",
            "finite x and z components", "NaN or infinite");
    require(!s.wind.enabled || glm::length(s.wind.direction) > 0, "wind_direction", "a non-zero x-z direction", 0);
    require(std::isfinite(s.wind.speed) && s.wind.speed >= 0, "wind_speed", ">= 0 m/s", s.wind.speed);
    require(std::isfinite(s.wind.gust) && s.wind.gust >= 0, "wind_gust", ">= 0", s.wind.gust);
    require(std::isfinite(s.wind.gust_scale) && s.wind.gust_scale > 0, "wind_gust_scale", "> 0 m", s.wind.gust_scale);
    require(std::isfinite(s.wind.gust_period) && s.wind.gust_period > 0, "wind_gust_period", "> 0 s",
            s.wind.gust_period);
    require(std::isfinite(s.repose.angle_deg) && s.repose.angle_deg >= 0 && s.repose.angle_deg < 90,
            "repose_angle", "an angle in [0, 90) degrees", s.repose.angle_deg);
    require(s.repose.relax > 0 && s.repose.relax <= 0.5, "repose_relax", "a fraction in (0, 0.5]", s.repose.relax);
    require(s.stabilise_every >= 1, "stabilise_every", ">= 1 step", s.stabilise_every);
    require(s.repose_sweeps >= 0, "repose_sweeps", ">= 0", s.repose_sweeps);
    require(std::isfinite(s.drift.threshold_deg) && s.drift.threshold_deg >= 0 && s.drift.threshold_deg < 90,
            "drift_threshold", "an angle in [0, 90) degrees", s.drift.threshold_deg);
    require(s.drift.rate >= 0 && s.drift.rate <= 0.5, "drift_rate", "a fraction in [0, 0.5]", s.drift.rate);
    require(s.drift_sweeps >= 0, "drift_sweeps", ">= 0", s.drift_sweeps);
    require(std::isfinite(s.time_step) && s.time_step > 0 && s.time_step <= 1, "time_step",
            "a step dt in (0, 1] s", s.time_step);
}

ParticleSettings derive_particle_settings(const SimulationSettings& s, const Heightfield& g) {
    ParticleSettings p;
    p.pool = s.pool;
    p.terminal_speed = s.terminal_speed;
    p.flurry = s.flurry;
    p.lifespan = s.lifespan;
    p.birth_ramp = s.birth_ramp;
    p.epsilon = s.epsilon;
    const double ground_max = g.max_top();
    const double ground_mean =
        std::accumulate(g.top().begin(), g.top().end(), 0.0) / double(g.size());
    p.spawn_y0 = ground_max + s.spawn_height;
    p.spawn_y1 = p.spawn_y0 + s.spawn_depth;
    p.prewarm_y0 = ground_max;
    // Mean fall time from the spawn volume; the wind carries flakes this far,
    // so the spawn volume sits that far upwind of the grid.
    const double fall_time = (0.5 * (p.spawn_y0 + p.spawn_y1) - ground_mean) / s.terminal_speed;
    const glm::dvec2 drift = s.wind.enabled && glm::length(s.wind.direction) > 0
                                 ? glm::normalize(s.wind.direction) * s.wind.speed * fall_time
                                 : glm::dvec2(0.0);
    p.grid_x0 = g.x0(); p.grid_x1 = g.x1(); p.grid_z0 = g.z0(); p.grid_z1 = g.z1();
    p.ground_mean = ground_mean;
    p.spawn_x0 = g.x0() - drift.x; p.spawn_x1 = g.x1() - drift.x;
    p.spawn_z0 = g.z0() - drift.y; p.spawn_z1 = g.z1() - drift.y;
    // Steady state: pool / fall_time deposits per second spread over the grid.
    const double area = (g.x1() - g.x0()) * (g.z1() - g.z0());
    const double volume = s.accumulation_rate * area * fall_time / double(s.pool);
    p.deposit_quanta = int64_t(std::llround(volume / (Heightfield::kQuantum * g.cell_area())));
    return p;
}

Simulation::Simulation(const SimulationSettings& settings, Heightfield ground, uint64_t seed)
    : settings_(settings),
      seed_(seed),
      field_(std::move(ground)),
      wind_(settings.wind, seed),
      particles_((validate(settings), derive_particle_settings(settings, field_)), seed) {
    field_.refresh_top();
    const glm::dvec2 d = settings.wind.direction;
    settings_.drift.wind_x = d.x;
    settings_.drift.wind_z = d.y;
}

double Simulation::particle_volume() const {
    return double(particles_.settings().deposit_quanta) * Heightfield::kQuantum * field_.cell_area();
}

void Simulation::stabilise() {
    if (wind_.enabled())
        for (int k = 0; k < settings_.drift_sweeps && settings_.drift.rate > 0; ++k) drift_.sweep(field_, settings_.drift);
    for (int k = 0; k < settings_.repose_sweeps; ++k)
        if (repose_.sweep(field_, settings_.repose) == 0) break;
}

void Simulation::step() {
    const StepCounters c = particles_.step(steps_, dt(), wind_, field_);
    totals_.births += c.births;
    totals_.deposits += c.deposits;
    totals_.expired += c.expired;
    totals_.lost += c.lost;
    totals_.deposited_quanta += c.deposits * particles_.settings().deposit_quanta;
    ++steps_;
    if (settings_.stabilisation && steps_ % uint64_t(settings_.stabilise_every) == 0) stabilise();
}

void Simulation::advance_to(uint64_t target, const std::function<void(uint64_t)>& poll) {
    while (steps_ < target) {
        step();
        if (poll) poll(steps_);
    }
}

}  // namespace snowfx::accumulation
