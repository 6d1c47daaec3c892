// Which seeds the preset can hold (see seed_hold.h).
#include "grains/seed_hold.h"

#include "grains/spatial_hash.h"
#include "grains/sphere_volume.h"
#include "snowfx/common/constants.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::grains {

HoldAngles hold_angles(float pile_angle, float kinetic_friction) {
    return {std::min(pile_angle, std::atan(std::max(0.0f, kinetic_friction))), pile_angle};
}

SeedHold hold_seeds(const std::vector<SeedColumn>& columns, const std::vector<glm::vec4>& grains, float packing,
                    const HoldAngles& angles, const glm::vec3& up) {
    const size_t n = grains.size();
    SeedHold out;
    out.held.assign(n, 0);
    // On a face that holds.
    std::vector<glm::vec3> base;
    std::vector<uint32_t> base_id;
    float r_max = 0;
    for (size_t i = 0; i < n; ++i) {
        r_max = std::max(r_max, grains[i].w);
        if (i < columns.size() && columns[i].closed && columns[i].floor_slope <= angles.face) {
            out.held[i] = 1;
            base.emplace_back(grains[i]);
            base_id.push_back(uint32_t(i));
        }
    }
    // Leaning on them at no more than the angle: a search within the reach
    // (one cell of the grid around the seed's covers it).
    const float reach = kHoldReach * r_max, tan_a = std::tan(angles.wedge);
    if (!base.empty() && reach > 0) {
        SpatialHash grid;
        grid.build(base, reach);
        std::vector<uint8_t> leans(n, 0);
        tbb::parallel_for(size_t(0), n, [&](size_t i) {
            if (out.held[i] || i >= columns.size()) return;
            const SeedColumn& ci = columns[i];
            // On the host (not over air, not under an overhang).
            if (!ci.closed || ci.floor_slope > float(common::kHalfPi)) return;
            const glm::vec3 p(grains[i]);
            const float top_i = glm::dot(p, up) + grains[i].w;
            bool found = false;
            grid.for_each_candidate(p, [&](uint32_t k) {
                if (found) return;
                const uint32_t j = base_id[k];
                const SeedColumn& cj = columns[j];
                // A floor that holds below this one's (a concave corner:
                // the steep face rises from it), snow there reaching up to
                // this grain's top within the angle.
                if (cj.floor > ci.floor) return;
                const glm::vec3 d = base[k] - p;
                const float across = glm::length(d - glm::dot(d, up) * up);
                if (across <= reach && top_i <= compacted_top(cj, grains[j].w, packing) + across * tan_a)
                    found = true;
            });
            leans[i] = found;
        });
        for (size_t i = 0; i < n; ++i) out.held[i] |= leans[i];
    }
    for (size_t i = 0; i < n; ++i)
        if (!out.held[i]) {
            ++out.dropped;
            const double r = grains[i].w;
            out.dropped_m3 += sphere_volume(r);
        }
    return out;
}

void drop_unheld(const SeedHold& hold, std::vector<glm::vec4>& grains, std::vector<SeedColumn>& columns) {
    size_t k = 0;
    for (size_t i = 0; i < grains.size(); ++i) {
        if (!hold.held[i]) continue;
        grains[k] = grains[i];
        if (i < columns.size()) columns[k] = columns[i];
        ++k;
    }
    grains.resize(k);
    if (columns.size() > k) columns.resize(k);
}

}  // namespace snowfx::plugin::grains
