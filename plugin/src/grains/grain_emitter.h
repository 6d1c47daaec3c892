// A pour source: grains of one radius entering the simulation at a steady
// rate through a horizontal disc (a funnel's mouth), falling from it.
//
// Grain k of the stream is due at time start + k / rate_grains (rate_grains
// = rate / (4/3 π r³), rate the grains' solid volume per second) until the
// source's duration has passed. A due grain enters at a point of the disc
// drawn from the seed and k (uniform over the disc; a point source, radius
// 0, jitters by a tenth of a radius), moving at `velocity`. Where that point
// is taken (another grain within 2.2 r of it) it tries again elsewhere a few
// times this substep and otherwise waits: a grain that cannot enter is
// late, never overlapped, so a source that pours faster than its mouth can
// pass grains pours at the rate the mouth allows (stat pour_late).
// Everything is drawn from (seed, k, attempt) and decided in grain order:
// the stream does not depend on the thread count.
#pragma once

#include "grains/pbd_solver.h"

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::plugin::grains {

struct EmitterSettings {
    glm::vec3 position{0.0f};  // m: the disc's centre
    float radius = 0;          // m: the disc's radius (0: a point)
    glm::vec3 velocity{0.0f, -0.5f, 0.0f};  // m/s of a grain entering
    float rate = 0;            // m³/s of grain (solid) volume, >= 0
    float start = 0;           // s
    float duration = 0;        // s, >= 0
    float grain_radius = 0;    // m, > 0
    uint64_t seed = 0;
};

// Throws plugin::InvalidArgument naming the first bad setting with `prefix`
// ("pour_rate: expected ...").
void validate(const EmitterSettings& e, const char* prefix = "pour_");

class GrainEmitter {
public:
    explicit GrainEmitter(const EmitterSettings& settings);
    // Adds the grains due by t_end (the end of the substep about to run)
    // that find a free spot. Returns how many entered.
    size_t emit(GrainSolver& solver, double t_end);
    size_t emitted() const { return emitted_; }
    // Grains due by t_end, entered or not.
    size_t due(double t_end) const;
    // The total the source pours (all grains due by its end).
    size_t total() const;

private:
    EmitterSettings s_;
    double per_second_;  // grains per second
    size_t emitted_ = 0;
};

}  // namespace snowfx::plugin::grains
