// The blocked-sky measure of issue 25's settling rule, shared by the tests
// (test_blocked_sky.cpp) and bench_plugin_cover_settle: snow resting under a
// fully blocked fall cone beyond the drip line (one sample spacing from every
// sample that sees the sky).
#pragma once

#include "cover/coverage.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace snowfx::test {

struct UnderBlockedSky {
    size_t samples = 0;  // upward-facing, exposure 0, beyond a spacing of the drip line
    size_t snowy = 0;    // of which carry snow
    double kg = 0;       // their snow
};

// Upward-facing samples whose whole fall cone is blocked (exposure 0) and
// that lie more than one sample spacing from every open sample (beyond the
// drip line), and the snow they hold; over a hash grid of the open samples
// (cells of a spacing, positions relative to the first sample so the grid
// works far from the origin).
inline UnderBlockedSky under_blocked_sky(const std::vector<plugin::cover::CoveredSurface>& surfaces, double spacing, double density) {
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
    for (const auto& c : surfaces)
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
            if (c.thickness[v] > 0) ++out.snowy, out.kg += c.thickness[v] * c.area[v] * density;
        }
    return out;
}

}  // namespace snowfx::test
