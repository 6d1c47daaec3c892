// Starting the fill at rest: compaction of the jittered seeds and the grains
// that may start asleep (grain_start.h).
#include "grains/grain_start.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::grains {
namespace {

// Distance along dir from p (inside region) to the region's boundary: sphere
// tracing, each step the region's distance there (nothing nearer), at least
// `least` so it ends at the boundary within that. Negative: not found.
float to_boundary(const HostSdf& region, const glm::vec3& p, const glm::vec3& dir, float least) {
    float t = 0;
    for (int k = 0; k < 512; ++k) {
        const float d = region.distance(p + t * dir);
        if (d >= 0) return t;
        t += std::max(-d, least);
    }
    return -1;
}

}  // namespace

SeedColumn seed_column(const HostSdf& region, const HostSdf* host, const glm::vec3& p, float radius,
                       const glm::vec3& up) {
    SeedColumn c;
    const float least = 0.05f * radius;
    const float below = to_boundary(region, p, -up, least);
    const float above = to_boundary(region, p, up, least);
    if (below < 0 || above < 0) return c;
    const float h = glm::dot(p, up);
    c.floor = h - below, c.top = h + above;
    // The floor's slope is the host's there; a floor that is not the host
    // (air under the region) holds nothing: slope π.
    c.floor_slope = 3.1415927f;
    const glm::vec3 at = p - below * up;
    if (host && std::abs(host->distance(at)) <= radius) {
        const glm::vec3 n = host->normal(at);
        const float len = glm::length(n);
        if (len > 0.5f) c.floor_slope = std::acos(std::clamp(glm::dot(n, up) / len, -1.0f, 1.0f));
    }
    c.closed = true;
    return c;
}

float compaction_factor(float packing) { return std::clamp(kSeedPacking / packing, 0.0f, 1.0f); }

float compacted_top(const SeedColumn& c, float r, float packing) {
    const float f = compaction_factor(packing);
    return c.floor + r + f * std::max(0.0f, c.top - c.floor - 2 * r) + r;
}

std::vector<SeedColumn> compact_seeds(const HostSdf& region, const HostSdf* host, std::vector<glm::vec4>& grains,
                                      float packing, const glm::vec3& up) {
    std::vector<SeedColumn> cols(grains.size());
    const float f = compaction_factor(packing);
    tbb::parallel_for(size_t(0), grains.size(), [&](size_t i) {
        glm::vec4& g = grains[i];
        const float r = g.w;
        const glm::vec3 p(g);
        cols[i] = seed_column(region, host, p, r, up);
        if (!cols[i].closed) return;
        // The seeds' centres span [floor + r, top - r]; keep each grain's
        // height above floor + r, scaled by f. Along +y (the generator's
        // up) only y changes, bit for bit as before.
        const float base = cols[i].floor + r, h = glm::dot(p, up);
        const float to = base + f * std::max(0.0f, h - base);
        if (up == kUp) g.y = to;
        else g = glm::vec4(p + (to - h) * up, r);
    });
    return cols;
}

std::vector<uint8_t> buried_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec3>& positions,
                                  const std::vector<float>& radii, float packing, float depth_radii, float max_slope,
                                  const glm::vec3& up) {
    std::vector<uint8_t> out(positions.size(), 0);
    for (size_t i = 0; i < positions.size() && i < columns.size(); ++i) {
        const SeedColumn& c = columns[i];
        if (!c.closed || c.floor_slope > max_slope) continue;
        const float r = radii[i];
        out[i] = compacted_top(c, r, packing) - glm::dot(positions[i], up) >= depth_radii * r;
    }
    return out;
}

StartAtRest start_at_rest(GrainSolver& solver, const std::vector<SeedColumn>& columns, float packing,
                          float depth_radii, float max_slope, bool credit_top, const glm::vec3& up) {
    GrainState state = solver.state();
    const auto buried = buried_seeds(columns, state.x, state.r, packing, depth_radii, max_slope, up);
    StartAtRest out;
    for (size_t i = 0; i < buried.size(); ++i) {
        if (buried[i]) {
            // Asleep, its sleep clock full and its ball around where it rests.
            state.asleep[i] = 1, state.slow[i] = solver.settings().sleep_time, state.anchor[i] = state.x[i];
            state.v[i] = glm::vec3(0.0f), state.omega[i] = glm::vec3(0.0f);
            ++out.asleep;
            continue;
        }
        // Above the buried ones, on a face that holds: awake, its sleep clock
        // full and its ball where it rests, so the solver's own test decides
        // at the end of its first substep: asleep if that substep found it
        // in contact and still in its ball, the clock started again if not.
        if (credit_top && i < columns.size() && columns[i].closed && columns[i].floor_slope <= max_slope) {
            state.slow[i] = solver.settings().sleep_time, state.anchor[i] = state.x[i];
            ++out.credited;
        }
    }
    solver.restore(std::move(state));
    return out;
}

size_t start_buried_asleep(GrainSolver& solver, const std::vector<SeedColumn>& columns, float packing,
                           float depth_radii, float max_slope, const glm::vec3& up) {
    return start_at_rest(solver, columns, packing, depth_radii, max_slope, false, up).asleep;
}

}  // namespace snowfx::plugin::grains
