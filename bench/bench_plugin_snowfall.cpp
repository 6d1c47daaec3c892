// Plugin side of issue 8's table: time to produce the instances of one frame
// (10k, 100k, 1M flakes of 6 prototypes) and the bytes they take, against the
// bytes the same flakes would take flattened (copied geometry). The
// renderer's BVH build, peak memory and samples per second are measured in
// the renderer's own benchmark.
#include "abi/generator.h"
#include "harness/harness.h"
#include "snowfall/snowfall_generator.h"

#include <cstdio>
#include <string>
#include <vector>

using namespace snowfx::plugin;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_snowfall", Kind::speed,
                 "Time and bytes of one frame's snowfall instances (10k, 100k, 1M flakes of 6 prototypes) against flattened copies.",
                 {});

int run(Run& b) {
    const Generator gen = snowfall::make_snowfall();
    const Generator* g = &gen;
    std::printf("%-9s %-10s %-12s %-14s %-16s %-10s\n", "flakes", "frame s", "instances MB", "B/instance",
                "flattened MB", "ratio");
    for (double count : {1e4, 1e5, 1e6}) {
        std::vector<snowfx_param_value> v(1);
        v[0].struct_size = sizeof(snowfx_param_value);
        v[0].name = "count";
        v[0].type = SNOWFX_PARAM_INT;
        v[0].number[0] = count;
        snowfx_generate_input in{};
        in.struct_size = sizeof in;
        in.params = v.data();
        in.param_count = 1;
        in.seed = 1;
        in.time = 1.0;
        in.shutter = 1.0 / 48;
        in.fps = 24;
        Params p = Params::from_input(g->params, in);
        Context ctx(in);
        // The first call also grows the 6 prototypes (cached afterwards, like an animation).
        { Output warm; g->run(ctx, p, warm); }
        const auto t0 = Clock::now();
        Output out;
        g->run(ctx, p, out);
        const double s = seconds_since(t0);
        const auto& inst = out.instances.at(0);
        const double bytes = double(inst.transforms.size() * 4 + inst.prototype_ids.size() * 4);
        double tri = 0, verts = 0;
        for (auto& m : out.prototypes) { tri += m.indices.size() / 3.0; verts += m.positions.size(); }
        // Flattened: every flake a copy of its prototype (12 B per vertex, 12 B per triangle).
        const double flat = count * (12 * verts + 12 * tri) / out.prototypes.size();
        std::printf("%-9.0f %-10.3f %-12.1f %-14.1f %-16.1f %-10.0f\n", count, s, bytes / 1048576.0, bytes / count,
                    flat / 1048576.0, flat / bytes);
        const std::string n = std::to_string(long(count)) + " flakes: ";
        b.figure(n + "frame", s, "s");
        b.figure(n + "bytes per instance", bytes / count, "B");
        b.ratio(n + "flattened / instanced bytes", flat, bytes);
    }
    b.figure("peak RSS", peak_rss_mb(), "MB");
    return 0;
}
