// The blocked-sky measure of issue 25's settling rule, shared by the tests
// (test_blocked_sky.cpp) and bench_plugin_cover_settle: snow resting under a
// fully blocked fall cone beyond the drip line (one sample spacing from every
// sample that sees the sky).
//
// The rule (issue 25, deliver 1): snow never comes to rest on an
// upward-facing surface whose fall cone is blocked, "unless it got there by
// falling from directly above it". So the snow found there is split by the
// route that brought it (the settler's record, cover/snow_route.h) and by
// whether the sample's straight-up ray is open (the settler's vertical ray,
// cover/clearance.h): snow that fell from open sky onto a sample open
// straight up is allowed (`allowed_kg`, reported beside the measure); every
// other gram is not (`forbidden_kg`, the measure): snow that slid, spread or
// overflowed in, fell from under a shelter, or lies where the sky is blocked
// straight up too (a fall's repose cone reaching in under the overhang).
#pragma once

#include "cover/clearance.h"
#include "cover/coverage.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace snowfx::test {

struct UnderBlockedSky {
    size_t samples = 0;  // upward-facing, exposure 0, beyond a spacing of the drip line
    size_t snowy = 0;    // of which carry snow
    double kg = 0;       // their snow
    // With the ray scene: kg by [straight up open][route]; `unrouted` has no
    // record of the settler (not put there by the settling).
    std::array<std::array<double, plugin::cover::kSnowRoutes>, 2> by_route{};
    double unrouted = 0;
    double allowed_kg = 0;    // fell from open sky, sample open straight up
    double forbidden_kg = 0;  // the rest (kg = allowed_kg + forbidden_kg, to rounding)
};

// Upward-facing samples whose whole fall cone is blocked (exposure 0) and
// that lie more than one sample spacing from every open sample (beyond the
// drip line), and the snow they hold; over a hash grid of the open samples
// (cells of a spacing, positions relative to the first sample so the grid
// works far from the origin). `rays` (may be null: then every gram counts
// as forbidden) is the cover's ray scene, `lift` the settler's ray lift
// (1e-5 of the scene's size).
inline UnderBlockedSky under_blocked_sky(const std::vector<plugin::cover::CoveredSurface>& surfaces, double spacing,
                                         double density, const plugin::core::RayScene* rays = nullptr,
                                         double lift = 0) {
    const double h = spacing;
    glm::dvec3 o(0);
    for (const auto& c : surfaces)
        if (!c.positions.empty()) {
            o = glm::dvec3(c.positions[0]);
            break;
        }
    auto cell = [&](const glm::vec3& p) { return glm::ivec3(glm::floor((glm::dvec3(p) - o) / h)); };
    auto key = [](glm::ivec3 c) {
        return (uint64_t(uint32_t(c.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffff) << 21) |
               (uint32_t(c.z) & 0x1fffff);
    };
    std::unordered_multimap<uint64_t, glm::vec3> open;
    for (const auto& c : surfaces)
        for (size_t v = 0; v < c.positions.size(); ++v)
            if (c.exposure[v] > 0) open.emplace(key(cell(c.positions[v])), c.positions[v]);
    UnderBlockedSky out;
    for (const auto& c : surfaces) {
        std::unordered_map<uint32_t, const plugin::cover::RoutedSnow*> routes;
        for (const auto& r : c.dark_routes) routes[r.vertex] = &r;
        for (size_t v = 0; v < c.positions.size(); ++v) {
            if (c.exposure[v] > 0 || c.support[v].y < 0.05f) continue;
            bool near = false;
            const glm::ivec3 k = cell(c.positions[v]);
            for (int dz = -1; dz <= 1 && !near; ++dz)
                for (int dy = -1; dy <= 1 && !near; ++dy)
                    for (int dx = -1; dx <= 1 && !near; ++dx) {
                        auto r = open.equal_range(key(k + glm::ivec3(dx, dy, dz)));
                        for (auto it = r.first; it != r.second && !near; ++it)
                            near = glm::length(glm::dvec3(it->second) - glm::dvec3(c.positions[v])) <= h;
                    }
            if (near) continue;
            ++out.samples;
            if (!(c.thickness[v] > 0)) continue;
            const double kg = c.thickness[v] * c.area[v] * density;
            ++out.snowy, out.kg += kg;
            const bool up_open = rays && std::isinf(plugin::cover::clearance_above(*rays, c.positions[v], lift));
            const auto it = routes.find(uint32_t(v));
            double routed = 0;
            if (it != routes.end())
                for (double r : it->second->kg) routed += r;
            if (!(routed > 0)) {
                out.unrouted += kg, out.forbidden_kg += kg;
                continue;
            }
            for (size_t r = 0; r < plugin::cover::kSnowRoutes; ++r) {
                const double part = kg * it->second->kg[r] / routed;
                out.by_route[up_open][r] += part;
                if (up_open && r == size_t(plugin::cover::SnowRoute::fell_from_sky)) out.allowed_kg += part;
                else out.forbidden_kg += part;
            }
        }
    }
    return out;
}

}  // namespace snowfx::test
