// Figures for issue 6: growth time per flake and ns per cell update of the
// wedge automaton against the full-grid oracle (same run, same parameters),
// and time / peak memory of 10 variations at radius 200.
//   bench_plugin_flakes [--oracle-400]   (the radius-400 oracle takes minutes)
#include "../tests/plugin_flakes/flake_oracle.h"
#include "harness/harness.h"

#include "flakes/flake_mesh.h"
#include "flakes/flake_image.h"
#include "flakes/flake_variations.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>

using namespace snowfx::plugin::flakes;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_flakes", Kind::speed,
                 "Flake growth: wedge automaton against the full-grid oracle (same run), ns per cell update; 10 variations' time and memory.",
                 {{"oracle_400", "off", "also time the radius-400 oracle (minutes)"}});

namespace {

GrowthParams dendrite(int radius) {
    GrowthParams p;
    p.alpha = 1.0; p.beta = 0.4; p.gamma = 0.001; p.radius = radius;
    return p;
}
int64_t disc_cells(int R) {
    int64_t n = 0;
    const int L = R + R / 6 + 2;
    for (int q = -2 * L; q <= 2 * L; ++q)
        for (int r = -2 * L; r <= 2 * L; ++r) n += norm2(q, r) <= int64_t(R) * R;
    return n;
}

struct WedgeRun { double seconds, cpu; int steps; int64_t updates; double fill; };
WedgeRun run_wedge(int R) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    FlakeGrowth g(dendrite(R));
    g.run();
    return {seconds_since(t0), process_cpu_seconds() - c0, g.field().steps(), g.cell_updates(), g.field().fill_fraction()};
}

}  // namespace

int run(Run& b) {
    const bool oracle400 = b.yes("oracle_400");
    std::printf("threads available to oneTBB: %d\n\n", tbb::info::default_concurrency());

    // 1. Variations first, so the process's peak RSS is theirs.
    {
        const double rss0 = peak_rss_mb();
        const double cpu0 = process_cpu_seconds();
        auto t0 = Clock::now();
        size_t grid = 0;
        int64_t triangles = 0;
        double grow_s = 0;
        auto tg = Clock::now();
        for_each_variation(dendrite(200), VariationSpread{}, 10, [&](int, const FlakeField& f) {
            grow_s += seconds_since(tg);
            grid = std::max(grid, f.memory_bytes());
            FlakeMesh m = mesh_flake(f, FlakeMeshParams{});
            triangles += int64_t(m.triangle_count());
            render_flake_image(FlakeRaster(f), 256);
            tg = Clock::now();
        });
        const double total = seconds_since(t0), cpu = process_cpu_seconds() - cpu0;
        std::printf("10 variations, radius 200 (alpha 1 +- 0.002, beta 0.4 +- 0.002, gamma 0.001 +- 10 %%):\n");
        std::printf("  growth %.2f s (%.3f s per flake), growth + mesh (4k budget) + 256 px image %.2f s wall, %.2f s CPU\n",
                    grow_s, grow_s / 10, total, cpu);
        std::printf("  peak RSS %.1f MB (was %.1f MB before), wedge grid %.2f MB, %lld triangles in all\n",
                    peak_rss_mb(), rss0, grid / 1048576.0, (long long)triangles);
        b.figure("10 variations: growth per flake", grow_s / 10, "s");
        b.figure("10 variations: growth + mesh + image, wall", total, "s");
        b.figure("10 variations: peak RSS", peak_rss_mb(), "MB");
        std::printf("\n");
    }

    // 2. Wedge vs full grid, alpha 1, beta 0.4, gamma 0.001.
    std::printf("%-7s %-6s %-10s %-12s %-12s %-12s %-12s %-9s\n", "radius", "steps", "fill", "wedge s", "wedge ns/upd",
                "oracle s", "oracle ns/upd", "speed-up");
    for (int R : {100, 200, 400}) {
        const WedgeRun w = run_wedge(R);
        // Single-threaded wedge, for the share of the speed-up that is not threads.
        WedgeRun w1;
        {
            tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
            w1 = run_wedge(R);
        }
        double os = -1, ons = -1, ocpu = -1;
        const int64_t disc = disc_cells(R);
        if (R <= 200 || oracle400) {
            snowfx::test::FullGridFlake o(dendrite(R));
            const auto t0 = Clock::now();
            const double c0 = process_cpu_seconds();
            const int steps = o.run();
            os = seconds_since(t0);
            ocpu = process_cpu_seconds() - c0;
            ons = os * 1e9 / (double(steps) * double(disc));
            if (steps != w.steps) std::printf("  !! oracle took %d steps, wedge %d\n", steps, w.steps);
        }
        std::printf("%-7d %-6d %-10.4f %-12.3f %-12.2f ", R, w.steps, w.fill, w.seconds, w.seconds * 1e9 / double(w.updates));
        if (os >= 0) std::printf("%-12.2f %-12.2f %-9.1f", os, ons, os / w.seconds);
        else std::printf("%-12s %-12s %-9s", "(skipped)", "", "");
        std::printf("  [1 thread: %.3f s wall, %.3f s CPU = %.2f ns/upd; oracle CPU %.2f s = %.2f ns/upd; CPU speed-up 1 thread %.1f;"
                    " wedge updates %.1f %% of steps x disc]\n",
                    w1.seconds, w1.cpu, w1.cpu * 1e9 / double(w1.updates), ocpu,
                    ocpu > 0 ? ocpu * 1e9 / (double(w.steps) * double(disc)) : -1.0, ocpu > 0 ? ocpu / w1.cpu : -1.0,
                    100.0 * double(w.updates) / (double(w.steps) * double(disc)));
        const std::string r = "radius " + std::to_string(R) + ": ";
        b.figure(r + "wedge ns per cell update", w.seconds * 1e9 / double(w.updates), "ns");
        if (os >= 0) b.ratio(r + "speed-up over the full-grid oracle", os, w.seconds);
    }
    std::printf("\nns/upd: wall time per cell actually computed (wedge: 1/12 of the disc and only the\n"
                "disturbed rows; oracle: every disc cell every step, mask recomputed each step).\n");
    if (!oracle400) std::printf("radius-400 oracle skipped (minutes on this machine); run with --oracle-400.\n");
    return 0;
}
