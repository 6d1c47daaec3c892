// Accumulation benchmark: simulation steps per second at 1M particles on a
// 1024^2 heightfield, stabilisation off and on (exact repose of every step's
// deposits, wind drift + exact repose every drift_every steps; target: on <=
// 1.3x off, both measured in this run), the steepest snow slope at the end,
// and the cost of meshing a frame. Off and on alternate `rounds` times, each
// run from the same start, and the ratio is the medians' (outside load on a
// shared machine then spoils one round, not the figure).
#include "accumulation/meshing.h"
#include "accumulation/repose.h"
#include "accumulation/simulation.h"
#include "accumulation/terrain.h"
#include "harness/harness.h"
#include "snowfx/common/constants.h"

#include <tbb/info.h>

#include <cmath>
#include <cstdio>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_accumulation", Kind::speed,
                 "Accumulation steps per second at 1M particles on 1024^2 with wind, stabilisation off and on in the same run (target: on <= 1.3x off).",
                 {{"particles", "1000000", "particle pool"},
                  {"resolution", "1024", "heightfield cells per side"},
                  {"steps", "24", "timed steps per run (after one second of warm-up snowfall)"},
                  {"rounds", "3", "off/on runs alternated; the ratio is of the medians"}});

namespace {

// FNV-1a over the snow depths: an optimisation must leave the snow bit for bit the same.
uint64_t snow_hash(const Heightfield& f) {
    uint64_t h = 1469598103934665603ull;
    for (int64_t q : f.snow())
        for (int b = 0; b < 8; ++b) h = (h ^ ((uint64_t(q) >> (8 * b)) & 0xff)) * 1099511628211ull;
    return h;
}

}  // namespace

int run(Run& b) {
    const int64_t particles = b.integer("particles");
    const int resolution = int(b.integer("resolution"));
    const int steps = int(b.integer("steps")), rounds = int(b.integer("rounds"));
    if (particles < 1 || resolution < 8 || steps < 1 || rounds < 1)
        throw Error("particles, steps, rounds: expected >= 1; resolution: >= 8");
    std::printf("accumulation bench: %lld particles, %d^2 heightfield, %d steps, %d rounds, %d threads\n",
                (long long)particles, resolution, steps, rounds, tbb::info::default_concurrency());
    TerrainSettings terrain;
    terrain.resolution = resolution;
    SimulationSettings s;
    s.pool = particles;
    s.wind.enabled = true;  // gusts on: the most expensive particle path

    std::vector<double> per_step[2], cpu_per_step[2];
    for (int round = 0; round < rounds; ++round) {
        for (int stab = 0; stab < 2; ++stab) {
            s.stabilisation = stab == 1;
            Simulation sim(s, make_perlin_terrain(terrain, 1), 1);
            sim.advance_to(48);  // warm up: one second of snowfall so the field has snow to move
            const auto t0 = Clock::now();
            const double c0 = process_cpu_seconds();
            sim.advance_to(sim.steps_done() + uint64_t(steps));
            per_step[stab].push_back(seconds_since(t0) / steps);
            cpu_per_step[stab].push_back((process_cpu_seconds() - c0) / steps);
            std::printf("  round %d, stabilisation %-3s: wall %8.2f ms/step, cpu %8.2f ms/step  deposits so far %lld, "
                        "steepest snow slope %.2f deg (repose %.0f), snow hash %016llx\n",
                        round + 1, stab ? "on" : "off", 1e3 * per_step[stab].back(), 1e3 * cpu_per_step[stab].back(),
                        (long long)sim.totals().deposits, std::atan(max_snow_slope(sim.field())) * 180 / snowfx::common::kPi,
                        s.repose.angle_deg, (unsigned long long)snow_hash(sim.field()));
            if (stab == 1 && round + 1 == rounds) {
                const double c1 = process_cpu_seconds();
                for (int k = 0; k < 5; ++k) sim.stabilise();
                std::printf("  one drift pass (every %d steps, %d drift sweeps + exact repose): cpu %.2f ms\n",
                            s.drift_every, s.drift_sweeps, 1e3 * (process_cpu_seconds() - c1) / 5);
                const double c2 = process_cpu_seconds();
                const auto t2 = Clock::now();
                const auto snow = snow_mesh(sim.field(), 0.002, 4.0);
                const double t_snow = seconds_since(t2);
                const auto t3 = Clock::now();
                const auto ground = terrain_mesh(sim.field(), terrain_colors(terrain, sim.field(), 1), 4.0);
                const double t_terrain = seconds_since(t3);
                const auto t4 = Clock::now();
                const auto points = particle_points(sim.particles().pool(), 0.006, 1, sim.steps_done());
                const double t_points = seconds_since(t4);
                std::printf("  meshing a frame (wall): snow %.1f ms (%zu tris), terrain %.1f ms, points %.1f ms (%zu); "
                            "cpu total %.1f ms\n",
                            1e3 * t_snow, snow.indices.size() / 3, 1e3 * t_terrain, 1e3 * t_points, points.xyzr.size(),
                            1e3 * (process_cpu_seconds() - c2));
                (void)ground;
                b.figure("steepest snow slope at the end, stabilisation on", std::atan(max_snow_slope(sim.field())) * 180 / snowfx::common::kPi, "deg");
            }
        }
    }
    b.figure("stabilisation off: wall per step (median)", 1e3 * median(per_step[0]), "ms");
    b.figure("stabilisation on: wall per step (median)", 1e3 * median(per_step[1]), "ms");
    b.ratio("wall on / off (target <= 1.30)", median(per_step[1]), median(per_step[0]));
    b.ratio("cpu on / off", median(cpu_per_step[1]), median(cpu_per_step[0]));
    return 0;
}
