#include "accumulation/simulation.h"

#include "abi/generator.h"

#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace snowfx::plugin::accumulation {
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
    require(std::isfinite(s.repose.angle_deg) && s.repose.angle_deg >= 10 && s.repose.angle_deg < 90,
            "repose_angle", "an angle in [10, 90) degrees", s.repose.angle_deg);
    require(s.drift_every >= 1, "drift_every", ">= 1 step", s.drift_every);
    require(std::isfinite(s.drift.threshold_deg) && s.drift.threshold_deg >= 0 && s.drift.threshold_deg < 90,
            "drift_threshold", "an angle in [0, 90) degrees", s.drift.threshold_deg);
    require(s.drift.rate >= 0 && s.drift.rate <= 0.5, "drift_rate", "a fraction in [0, 0.5]", s.drift.rate);
    require(s.drift_sweeps >= 0, "drift_sweeps", ">= 0", s.drift_sweeps);
    require(std::isfinite(s.time_step) && s.time_step > 0 && s.time_step <= 1, "time_step",
            "a step dt in (0, 1] s", s.time_step);
    const EmitterSettings& e = s.emitter;
    require(std::isfinite(e.position.x) && std::isfinite(e.position.y) && std::isfinite(e.position.z),
            "emitter_position", "finite coordinates", "NaN or infinite");
    require(std::isfinite(e.radius) && e.radius >= 0, "emitter_radius", ">= 0 m", e.radius);
    require(std::isfinite(e.size.x) && std::isfinite(e.size.y) && e.size.x >= 0 && e.size.y >= 0, "emitter_size",
            "sides >= 0 m along x and z", std::to_string(e.size.x) + ", " + std::to_string(e.size.y));
    require(std::isfinite(e.rate) && e.rate >= 0, "emitter_rate", ">= 0 m^3/s", e.rate);
    require(e.shape != EmitterSettings::Shape::mesh || !e.triangles.empty(), "emitter_mesh",
            "a mesh with triangles", "none");
}

ParticleSettings derive_particle_settings(const SimulationSettings& s, const Heightfield& g) {
    ParticleSettings p;
    p.pool = s.pool;
    p.terminal_speed = s.terminal_speed;
    p.flurry = s.flurry;
    p.lifespan = s.lifespan;
    p.birth_ramp = s.birth_ramp;
    p.epsilon = s.epsilon;
    p.prewarm_y0 = g.max_top();
    const EmitterSettings& e = s.emitter;
    using Shape = EmitterSettings::Shape;
    double volume_rate = 0;  // m^3/s of lying snow
    if (e.shape == Shape::sky) {
        const double ground_mean = std::accumulate(g.top().begin(), g.top().end(), 0.0) / double(g.size());
        const double y0 = g.max_top() + s.spawn_height, y1 = y0 + s.spawn_depth;
        // Mean fall time from the sky; the wind carries flakes this far, so
        // the sky sits that far upwind of the grid.
        const double fall_time = (0.5 * (y0 + y1) - ground_mean) / s.terminal_speed;
        const glm::dvec2 drift = s.wind.enabled && glm::length(s.wind.direction) > 0
                                     ? glm::normalize(s.wind.direction) * s.wind.speed * fall_time
                                     : glm::dvec2(0.0);
        p.emitter = Emitter::box({g.x0() - drift.x, y0, g.z0() - drift.y}, {g.x1() - drift.x, y1, g.z1() - drift.y});
        volume_rate = s.accumulation_rate * (g.x1() - g.x0()) * (g.z1() - g.z0());
    } else {
        const glm::dvec3 c = e.position;
        if (e.shape == Shape::point) p.emitter = Emitter::box(c, c);
        if (e.shape == Shape::disc) p.emitter = Emitter::disc(c, e.radius);
        if (e.shape == Shape::rectangle) {
            const glm::dvec3 half(0.5 * e.size.x, 0.0, 0.5 * e.size.y);
            p.emitter = Emitter::box(c - half, c + half);
        }
        if (e.shape == Shape::mesh) {
            try {
                p.emitter = Emitter::mesh(e.triangles);
            } catch (const std::invalid_argument&) {
                throw plugin::InvalidArgument("emitter_mesh: expected a mesh with area, got none");
            }
        }
        const glm::dvec3 m = p.emitter.centroid();
        const double ground = g.surface_at(float(m.x), float(m.z));
        if (!(m.y > ground)) {
            std::ostringstream msg;
            msg << (e.shape == Shape::mesh ? "emitter_mesh" : "emitter_position") << ": expected above the ground ("
                << ground << " m at x " << m.x << ", z " << m.z << "), got a height of " << m.y << " m";
            throw plugin::InvalidArgument(msg.str());
        }
        volume_rate = e.rate;
        p.prewarm_y0 = ground;
    }
    // Each of the pool's particles carries its share of the rate for the time it is away.
    p.quanta_per_second = volume_rate / double(s.pool) / (Heightfield::kQuantum * g.cell_area());
    return p;
}

Simulation::Simulation(const SimulationSettings& settings, Heightfield ground, uint64_t seed)
    : settings_(settings),
      seed_(seed),
      field_(std::move(ground)),
      wind_(settings.wind, seed),
      particles_((validate(settings), derive_particle_settings(settings, field_)), seed),
      repose_(seed) {
    field_.refresh_top();
    const glm::dvec2 d = settings.wind.direction;
    settings_.drift.wind_x = d.x;
    settings_.drift.wind_z = d.y;
    // The starting snow (normally none) obeys the rule from the start.
    if (settings_.stabilisation) {
        totals_.outflow_quanta += repose_.stabilise(field_, settings_.repose);
        surface_ = field_.top();
        inbox_.assign(field_.size(), 0);
    }
}

void Simulation::stabilise() {
    settle();
    if (wind_.enabled())
        for (int k = 0; k < settings_.drift_sweeps && settings_.drift.rate > 0; ++k) drift_.sweep(field_, settings_.drift);
    totals_.outflow_quanta += repose_.stabilise(field_, settings_.repose);
}

void Simulation::settle_now() {
    totals_.outflow_quanta += repose_.place(field_, settings_.repose);
    settled_ = true;
    if (drift_due_) stabilise();
}

void Simulation::settle() {
    if (settled_) return;
    surface_ = field_.top();  // the surface the next step's particles see
    settle_now();
}

void Simulation::move_particles() {
    StepCounters c;
    if (!settings_.stabilisation) {
        c = particles_.step(steps_, dt(), wind_, field_);
    } else {
        if (settled_) {
            c = particles_.step(steps_, dt(), wind_, field_, inbox_.data(), &surface_);
        } else {
            surface_ = field_.top();
            tbb::task_group settling;
            settling.run([&] { settle_now(); });
            try {
                c = particles_.step(steps_, dt(), wind_, field_, inbox_.data(), &surface_);
            } catch (...) {
                settling.wait();
                throw;
            }
            settling.wait();
        }
        repose_.swap_queue(field_, inbox_);  // inbox_ gets the empty queue back
        settled_ = false;
        drift_due_ = wind_.enabled() && (steps_ + 1) % uint64_t(settings_.drift_every) == 0;
    }
    totals_.births += c.births;
    totals_.deposits += c.deposits;
    totals_.expired += c.expired;
    totals_.lost += c.lost;
    totals_.deposited_quanta += c.deposited_quanta;
    totals_.lost_quanta += c.lost_quanta;
    ++steps_;
}

void Simulation::advance_to(uint64_t target, const std::function<void(uint64_t)>& poll) {
    try {
        while (steps_ < target) {
            move_particles();
            if (poll) poll(steps_);
        }
    } catch (...) {
        settle();  // leave a whole state behind
        throw;
    }
    settle();
}

}  // namespace snowfx::plugin::accumulation
