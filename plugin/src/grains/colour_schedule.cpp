// Colour schedule of a Gauss–Seidel sweep (see colour_schedule.h).
#include "grains/colour_schedule.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace snowfx::plugin::grains {

void build_colour_schedule(const SpatialHash& hash, const std::vector<glm::vec3>& positions, const uint8_t* include,
                           ColourSchedule& out) {
    const size_t n = positions.size();
    // Colour per grain (8: not scheduled).
    std::vector<uint8_t> colour(n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            if (include && !include[i]) {
                colour[i] = 8;
                continue;
            }
            const glm::ivec3 c = hash.cell_of(positions[i]);
            colour[i] = uint8_t((c.x & 1) | (c.y & 1) << 1 | (c.z & 1) << 2);
        }
    });
    // The runs (one per key and colour present), each as its first grain,
    // its key and its colour.
    struct Run {
        uint32_t first_grain, key;
        uint8_t colour;
    };
    std::vector<Run> runs;
    uint32_t grains = 0;  // of the eight colours
    for (size_t k = 0, keys = hash.keys(); k < keys; ++k) {
        const uint32_t b = hash.key_begin(k), e = hash.key_begin(k + 1);
        unsigned present = 0;
        for (uint32_t s = b; s < e; ++s) {
            const uint32_t g = hash.grain(s);
            const uint8_t c = colour[g];
            if (c < 8 && !((present >> c) & 1u)) runs.push_back({g, uint32_t(k), c});
            if (c < 8) present |= 1u << c, ++grains;
        }
    }
    // Runs grouped by colour, and within a colour by their first grain: for
    // grains numbered in spatial order (SpatialHash::spatial_order) a sweep
    // then walks through memory instead of jumping from bucket to bucket
    // (the sparse hash's buckets are in random order). Runs of one colour do
    // not interact, so their order does not change the result.
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
        return a.colour != b.colour ? a.colour < b.colour : a.first_grain < b.first_grain;
    });
    out.colour_runs.fill(0);
    for (const Run& r : runs) ++out.colour_runs[r.colour + 1];
    for (int c = 0; c < 8; ++c) out.colour_runs[c + 1] += out.colour_runs[c];
    out.grains.resize(grains);
    out.run_start.resize(runs.size() + 1);
    // Fill: each run's grains in slot order (a cell's in increasing index).
    uint32_t cursor = 0;
    for (size_t k = 0; k < runs.size(); ++k) {
        out.run_start[k] = cursor;
        for (uint32_t s = hash.key_begin(runs[k].key), e = hash.key_begin(runs[k].key + 1); s < e; ++s) {
            const uint32_t g = hash.grain(s);
            if (colour[g] == runs[k].colour) out.grains[cursor++] = g;
        }
    }
    out.run_start[runs.size()] = cursor;
}

}  // namespace snowfx::plugin::grains
