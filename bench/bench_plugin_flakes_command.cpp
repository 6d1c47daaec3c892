// Figure for issue 28: `snowfx flake` end to end at radius 200 — what the
// command asks the plugin's flakes generator for (growth, mesh at the 4000
// triangle budget, 512 px image) — against a plain implementation measured
// in the same run: the full-grid Reiter automaton (tests' oracle) followed by
// the same mesh and image (the oracle's field is the wedge's, bit for bit, so
// that half is the same work). Medians of `runs` runs of ours; one oracle run.
// Then the command itself as a user runs it (`snowfx flake --radius 200 -o
// PNG --mesh PLY`, a new process: loading, plugin, generator, writing the
// files) and the executable's floor (`snowfx --version`: the dynamic loading
// of its libraries); the plain command is charged the same non-growth time.
// Then two commands that load the command module (src/cli/command_module.h),
// `snowfx --help` and `snowfx schema objects`, for their start-up.
#include "../tests/plugin_flakes/flake_oracle.h"
#include "harness/harness.h"

#include "flakes/flake_image.h"
#include "flakes/flake_mesh.h"
#include "flakes/flake_prototypes.h"

#include <tbb/info.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace snowfx::plugin::flakes;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_flakes_command", Kind::speed,
                 "`snowfx flake --radius 200` end to end, in the plugin and as a process, against the plain full-grid automaton in the same run.",
                 {{"runs", "5", "runs of ours (medians); the oracle runs once"}});

namespace {

// Wall time of a shell command (a new process), seconds.
double run_process(const std::string& cmd) {
    const auto t0 = Clock::now();
    if (std::system((cmd + " > /dev/null 2>&1").c_str()) != 0) throw Error("failed: " + cmd);
    return seconds_since(t0);
}

// The command's settings: snowfx flake --radius 200 (alpha 1, beta 0.4, gamma 0.001), size 512, budget 4000.
FlakeSettings command_settings() {
    FlakeSettings s;
    s.growth.alpha = 1.0;
    s.growth.beta = 0.4;
    s.growth.gamma = 0.001;
    s.growth.radius = 200;
    s.growth.seed = 1;
    s.count = 1;
    s.mesh.diameter = 0.003;
    s.mesh.triangle_budget = 4000;
    s.image_size = 512;
    return s;
}

}  // namespace

int run(Run& b) {
    const int runs = int(b.integer("runs"));
    if (runs < 1) throw Error("option runs: expected >= 1");
    const FlakeSettings s = command_settings();
    std::printf("threads available to oneTBB: %d\n", tbb::info::default_concurrency());

    // Ours, as the command runs it, and its parts.
    std::vector<double> total, grow, mesh, image, total_cpu;
    size_t triangles = 0;
    for (int r = 0; r < runs; ++r) {
        const double c0 = process_cpu_seconds();
        auto t0 = Clock::now();
        snowfx::plugin::Output out;
        append_flake_prototypes(s, nullptr, out);
        total.push_back(seconds_since(t0));
        total_cpu.push_back(process_cpu_seconds() - c0);
        triangles = out.prototypes[0].indices.size() / 3;
        t0 = Clock::now();
        const FlakeField field = grow_flake(s.growth);
        grow.push_back(seconds_since(t0));
        t0 = Clock::now();
        const FlakeRaster raster(field, s.mesh.relief);
        const FlakeMesh m = mesh_flake(raster, s.mesh);
        mesh.push_back(seconds_since(t0));
        t0 = Clock::now();
        render_flake_image(raster, s.image_size);
        image.push_back(seconds_since(t0));
        (void)m;
    }
    const double ours = median(total), g = median(grow), mi = median(mesh) + median(image);

    // The plain implementation: full-grid growth, then the same mesh and image.
    auto t0 = Clock::now();
    snowfx::test::FullGridFlake oracle(s.growth);
    const int steps = oracle.run();
    const double og = seconds_since(t0);
    const double baseline = og + mi;

    std::printf("snowfx flake --radius 200 (alpha 1, beta 0.4, gamma 0.001; %d steps; 512 px image; %zu triangles)\n",
                steps, triangles);
    std::printf("  ours, median of %d: %.3f s wall (%.3f s CPU): growth %.3f s, raster + mesh %.3f s, image %.3f s\n",
                runs, ours, median(total_cpu), g, median(mesh), median(image));
    std::printf("  plain full-grid growth %.3f s + the same mesh and image %.3f s = %.3f s\n", og, mi, baseline);
    b.ratio("growth speed-up over the full-grid automaton", og, g);
    b.ratio("speed-up end to end in the plugin", baseline, ours);

    // The command as a process, and the executable's floor.
    const std::string bin = SNOWFX_BIN, dir = std::filesystem::temp_directory_path().string();
    std::vector<double> cmd, floor, help, schema;
    for (int r = 0; r < runs; ++r) {
        cmd.push_back(run_process(bin + " flake --radius 200 -o " + dir + "/bench_flake.png --mesh " + dir + "/bench_flake.ply"));
        floor.push_back(run_process(bin + " --version"));
        help.push_back(run_process(bin + " --help"));
        schema.push_back(run_process(bin + " schema objects"));
    }
    const double c = median(cmd), f = median(floor), rest = c - f - ours;
    const double plain_cmd = og + (c - g);  // the same command with the full-grid growth
    std::printf("snowfx flake --radius 200 -o PNG --mesh PLY, median of %d processes: %.3f s wall\n", runs, c);
    std::printf("  executable floor (snowfx --version) %.3f s + generator %.3f s + plugin load and file writing %.3f s\n", f, ours, rest);
    std::printf("  plain command (full-grid growth) %.3f s\n", plain_cmd);
    b.figure("the command as a process (median)", c, "s");
    b.ratio("speed-up end to end (command)", plain_cmd, c);
    b.ratio("the same without the executable floor", plain_cmd - f, c - f);
    std::printf("commands that load the command module, median of %d: snowfx --help %.3f s, snowfx schema objects %.3f s\n",
                runs, median(help), median(schema));
    return 0;
}
