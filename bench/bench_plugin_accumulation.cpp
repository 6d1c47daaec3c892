// Accumulation benchmark: simulation steps per second at 1M particles on a
// 1024^2 heightfield, stabilisation off and on (exact repose of every step's
// deposits, wind drift + exact repose every drift_every steps; target: on <=
// 1.3x off, both measured in this run), the steepest snow slope at the end,
// and the cost of meshing a frame. Plain timing, printed.
//   bench_plugin_accumulation [particles=1000000] [resolution=1024] [steps=24]
#include "accumulation/meshing.h"
#include "accumulation/repose.h"
#include "accumulation/simulation.h"
#include "accumulation/terrain.h"

#include <tbb/info.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>

using namespace snowfx::plugin::accumulation;
using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}
// Process CPU time: on a shared machine wall time depends on the other load,
// CPU time (summed over our threads) does not.
static double cpu_since(std::clock_t c0) { return double(std::clock() - c0) / CLOCKS_PER_SEC; }
// FNV-1a over the snow depths: an optimisation must leave the snow bit for bit the same.
static uint64_t snow_hash(const Heightfield& f) {
    uint64_t h = 1469598103934665603ull;
    for (int64_t q : f.snow())
        for (int b = 0; b < 8; ++b) h = (h ^ ((uint64_t(q) >> (8 * b)) & 0xff)) * 1099511628211ull;
    return h;
}

int main(int argc, char** argv) {
    const int64_t particles = argc > 1 ? std::atoll(argv[1]) : 1000000;
    const int resolution = argc > 2 ? std::atoi(argv[2]) : 1024;
    const int steps = argc > 3 ? std::atoi(argv[3]) : 24;
    std::printf("accumulation bench: %lld particles, %d^2 heightfield, %d steps, %d threads\n",
                (long long)particles, resolution, steps, tbb::info::default_concurrency());
    TerrainSettings terrain;
    terrain.resolution = resolution;
    SimulationSettings s;
    s.pool = particles;
    s.wind.enabled = true;  // gusts on: the most expensive particle path

    double per_step[2] = {0, 0}, cpu_per_step[2] = {0, 0};
    for (int stab = 0; stab < 2; ++stab) {
        s.stabilisation = stab == 1;
        Simulation sim(s, make_perlin_terrain(terrain, 1), 1);
        sim.advance_to(48);  // warm up: one second of snowfall so the field has snow to move
        const auto t0 = Clock::now();
        const std::clock_t c0 = std::clock();
        sim.advance_to(sim.steps_done() + uint64_t(steps));
        per_step[stab] = seconds_since(t0) / steps;
        cpu_per_step[stab] = cpu_since(c0) / steps;
        std::printf("  stabilisation %-3s: wall %8.2f ms/step (%6.2f steps/s), cpu %8.2f ms/step (%6.2f steps/s per core)"
                    "  deposits so far %lld, steepest snow slope %.2f deg (repose %.0f), snow hash %016llx\n",
                    stab ? "on" : "off", 1e3 * per_step[stab], 1.0 / per_step[stab], 1e3 * cpu_per_step[stab],
                    1.0 / cpu_per_step[stab], (long long)sim.totals().deposits,
                    std::atan(max_snow_slope(sim.field())) * 180 / M_PI, s.repose.angle_deg,
                    (unsigned long long)snow_hash(sim.field()));
        if (stab == 1) {
            const std::clock_t c1 = std::clock();
            for (int k = 0; k < 5; ++k) sim.stabilise();
            std::printf("  one drift pass (every %d steps, %d drift sweeps + exact repose): cpu %.2f ms\n",
                        s.drift_every, s.drift_sweeps, 1e3 * cpu_since(c1) / 5);
            const std::clock_t c2 = std::clock();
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
                        1e3 * cpu_since(c2));
            (void)ground;
        }
    }
    std::printf("  ratio on/off: cpu %.3f, wall %.3f (target <= 1.30)\n", cpu_per_step[1] / cpu_per_step[0],
                per_step[1] / per_step[0]);
    return 0;
}
