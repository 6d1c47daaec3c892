// Reports of a grain settle for bench_plugin_grains: how the grains move
// substep by substep (its option motion), and where the grains that fell off
// were seeded (by the host's slope under the seed).
#pragma once

#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace snowfx::bench {

// Option motion: how many grains moved in the substep just run, by more
// than 0.05 r (about ten times the sleep threshold's step) and how: falling
// (the move mostly down), sliding (mostly sideways) or rising, and the
// mean drop of the moving grains in r. Early substeps every one, later every
// 20th; the substep at which half the grains first sleep.
inline void print_motion(const plugin::grains::GrainSolver& s, const std::vector<glm::vec3>& before, size_t substep,
                         float radius, const plugin::grains::SubstepStats& st, size_t& half_asleep, double wall) {
    if (half_asleep == 0 && 2 * st.sleeping >= s.size()) {
        half_asleep = substep + 1;
        std::printf("      half asleep after substep %zu, wall %.1f s\n", substep + 1, wall);
    }
    if (!(substep < 12 || (substep < 100 && substep % 10 == 0) || substep % 40 == 0)) return;
    size_t moving = 0, down = 0, side = 0, up = 0, free = 0;
    double drop = 0;
    const float g_dt2 = 9.81f / (480.0f * 480.0f);  // the step of a grain falling freely from rest
    for (size_t i = 0; i < before.size() && i < s.size(); ++i) {
        const glm::vec3 d = s.positions()[i] - before[i];
        if (glm::length(d) <= 0.05f * radius) continue;
        ++moving;
        drop -= d.y;
        const float h = std::sqrt(d.x * d.x + d.z * d.z);
        if (-d.y >= h) ++down; else if (d.y >= h) ++up; else ++side;
        // no contact at all: the step is the free fall's (v dt + g dt^2, v down)
        if (std::abs(d.x) < 1e-3f * radius && std::abs(d.z) < 1e-3f * radius && d.y < -0.9f * g_dt2) ++free;
    }
    std::printf("      substep %zu: moved > 0.05 r: %zu (%.1f %%): down %zu (free-falling %zu), sideways %zu, up %zu; "
                "mean drop %.3f r; asleep %zu, active %zu\n",
                substep, moving, 100.0 * double(moving) / double(s.size()), down, free, side, up,
                moving ? drop / double(moving) / radius : 0.0, st.sleeping, st.active);
}

// Where the grains that fell off were seeded: the host's slope there (the
// gradient of `slope_host`, a level set of the host with a band wide enough
// to reach every seed), in 10° bins, against every seed's.
inline void print_fall_origins(const plugin::grains::HostSdf& slope_host, const std::vector<glm::vec3>& seeds,
                               const std::vector<glm::vec3>& fallen) {
    constexpr int kBins = 18;
    auto bin_of = [&](const glm::vec3& p) {
        const glm::vec3 n = slope_host.normal(p);
        if (glm::length(n) < 0.5f) return -1;  // outside the band
        const float deg = glm::degrees(std::acos(std::clamp(n.y / glm::length(n), -1.0f, 1.0f)));
        return std::min(kBins - 1, int(deg / 10));
    };
    size_t all[kBins] = {}, off[kBins] = {}, none_all = 0, none_off = 0;
    for (auto& p : seeds) {
        const int b = bin_of(p);
        b < 0 ? ++none_all : ++all[b];
    }
    for (auto& p : fallen) {
        const int b = bin_of(p);
        b < 0 ? ++none_off : ++off[b];
    }
    std::printf("  fell off by the host's slope at the seed point (0 = flat top, 90 = wall, > 90 = overhang):\n");
    for (int b = 0; b < kBins; ++b)
        if (all[b])
            std::printf("    %3d-%3d deg: %7zu seeds, %6zu fell off (%.1f %%)\n", 10 * b, 10 * b + 10, all[b], off[b],
                        100.0 * double(off[b]) / double(all[b]));
    if (none_all) std::printf("    no slope (beyond the band): %zu seeds, %zu fell off\n", none_all, none_off);
}

}  // namespace snowfx::bench
