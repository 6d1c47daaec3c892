// Colour schedule of a Gauss–Seidel sweep (see colour_schedule.h).
#include "grains/colour_schedule.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace snowfx::grains {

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
    // Count runs (one per key and colour present) and grains per colour.
    std::array<uint32_t, 9> runs{}, grains{};
    for (size_t k = 0, keys = hash.keys(); k < keys; ++k) {
        unsigned present = 0;
        for (uint32_t s = hash.key_begin(k), e = hash.key_begin(k + 1); s < e; ++s) {
            const uint8_t c = colour[hash.grain(s)];
            if (c < 8) present |= 1u << c, ++grains[c];
        }
        for (int c = 0; c < 8; ++c) runs[c] += (present >> c) & 1u;
    }
    std::array<uint32_t, 8> run_cursor{}, grain_cursor{};
    out.colour_runs[0] = 0;
    uint32_t first_grain = 0;
    for (int c = 0; c < 8; ++c) {
        out.colour_runs[c + 1] = out.colour_runs[c] + runs[c];
        run_cursor[c] = out.colour_runs[c];
        grain_cursor[c] = first_grain;
        first_grain += grains[c];
    }
    out.grains.resize(first_grain);
    out.run_start.resize(out.colour_runs[8] + 1);
    out.run_start[out.colour_runs[8]] = first_grain;
    // Fill: runs of one colour in key order, their grains in slot (= index) order.
    for (size_t k = 0, keys = hash.keys(); k < keys; ++k) {
        const uint32_t b = hash.key_begin(k), e = hash.key_begin(k + 1);
        if (b == e) continue;
        unsigned present = 0;
        for (uint32_t s = b; s < e; ++s) {
            const uint8_t c = colour[hash.grain(s)];
            if (c < 8) present |= 1u << c;
        }
        for (int c = 0; c < 8; ++c) {
            if (!((present >> c) & 1u)) continue;
            out.run_start[run_cursor[c]++] = grain_cursor[c];
            for (uint32_t s = b; s < e; ++s) {
                const uint32_t g = hash.grain(s);
                if (colour[g] == c) out.grains[grain_cursor[c]++] = g;
            }
        }
    }
}

}  // namespace snowfx::grains
