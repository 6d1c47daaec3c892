// The pile-angle survey behind docs/grains.md: piles of each repose preset
// from several initial shapes (a poured stream, steep cones, a collapsing
// column; tests/plugin_grains/pile_shapes.h), settled at the generator's
// defaults until the grains sleep. Prints per pile the flank angle, the
// settle time and the most surface grains asleep on a slope steeper than the
// preset's angle + 5 deg; per preset and shape the mean and standard error
// over seeds.
//
//   GRAINS_PRESETS="coarse granular fine" GRAINS_SHAPES="pour cone68 cone80 column10"
//   GRAINS_SEEDS=5 GRAINS_SEED0=1 GRAINS_N=1000 GRAINS_MAX_S=4 bench_plugin_grains_shapes
// Overrides of the preset's settings for surveys (unset: the preset's):
//   GRAINS_MU, GRAINS_MUK, GRAINS_MUR, GRAINS_COHESION, GRAINS_STACKING,
//   GRAINS_ITERATIONS, GRAINS_SLEEP, GRAINS_SLEEP_TIME, GRAINS_ROTATION,
//   GRAINS_DAMPING, GRAINS_MAX_SLOPE (degrees; the slope limit, 0: none), GRAINS_SLIDE_MU,
//   GRAINS_SLIDE_DAMPING, GRAINS_SLEEP_STEEP (0/1), GRAINS_SLIDE_DEPTH, GRAINS_SLIDE_COHESION (0/1). GRAINS_PNG=dir writes a side splat of seed 0's piles.
#include "../tests/plugin_grains/pile_shapes.h"
#include "../tests/plugin_grains/splat_png.h"
#include "grains/grains_generator.h"
#include "grains/repose.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

using namespace snowfx::plugin::grains;

namespace {

// A variable's value, ',' and ':' read as spaces (lists).
std::string env(const char* name, const char* def) {
    const char* v = std::getenv(name);
    std::string s(v && *v ? v : def);
    for (char& c : s)
        if (c == ',' || c == ':') c = ' ';
    return s;
}

void override_float(const char* name, float& v) {
    const char* e = std::getenv(name);
    if (e && *e) v = float(std::atof(e));
}

}  // namespace

int main() {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                size_t(std::atoi(env("GRAINS_THREADS", "1").c_str())));
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    const int seeds = std::atoi(env("GRAINS_SEEDS", "5").c_str());
    const uint64_t seed0 = uint64_t(std::atoi(env("GRAINS_SEED0", "1").c_str()));
    const int n = std::atoi(env("GRAINS_N", "1000").c_str());
    const float max_s = float(std::atof(env("GRAINS_MAX_S", "4").c_str()));
    const float r = 0.01f, dt = kDefaultDt;
    const std::string png = env("GRAINS_PNG", "");
    std::istringstream presets(env("GRAINS_PRESETS", "coarse granular fine"));
    std::string preset_name;
    while (presets >> preset_name) {
        const ReposePreset& preset = repose_preset(preset_name);
        std::istringstream shapes(env("GRAINS_SHAPES", "pour cone68 cone80 column10"));
        std::string shape_name;
        while (shapes >> shape_name) {
            grains_test::PileShape shape;
            if (!grains_test::parse_shape(shape_name, shape)) {
                std::fprintf(stderr, "error: GRAINS_SHAPES: unknown shape '%s'\n", shape_name.c_str());
                return 1;
            }
            std::vector<double> angles;
            size_t steep_total = 0;
            for (int k = 0; k < seeds; ++k) {
                SolverSettings s = default_settings();
                apply(preset, s);
                override_float("GRAINS_MU", s.static_friction);
                override_float("GRAINS_MUK", s.kinetic_friction);
                override_float("GRAINS_MUR", s.rolling_resistance);
                override_float("GRAINS_COHESION", s.cohesion);
                override_float("GRAINS_STACKING", s.stacking);
                override_float("GRAINS_SLEEP", s.sleep_velocity);
                override_float("GRAINS_SLEEP_TIME", s.sleep_time);
                override_float("GRAINS_DAMPING", s.damping);
                float slope_deg = glm::degrees(s.max_slope);
                override_float("GRAINS_MAX_SLOPE", slope_deg);  // degrees, 0: no limit (the default)
                s.max_slope = glm::radians(slope_deg);
                override_float("GRAINS_SLIDE_MU", s.slide_friction);
                override_float("GRAINS_SLIDE_DAMPING", s.slide_damping);
                if (std::getenv("GRAINS_SLEEP_STEEP")) s.sleep_on_steep = std::atoi(std::getenv("GRAINS_SLEEP_STEEP")) != 0;
                if (std::getenv("GRAINS_SLIDE_DEPTH")) s.slide_depth = std::atoi(std::getenv("GRAINS_SLIDE_DEPTH"));
                if (std::getenv("GRAINS_SLIDE_COHESION"))
                    s.slide_cohesion = std::atoi(std::getenv("GRAINS_SLIDE_COHESION")) != 0;
                if (std::getenv("GRAINS_ITERATIONS")) s.iterations = std::atoi(std::getenv("GRAINS_ITERATIONS"));
                if (std::getenv("GRAINS_ROTATION")) s.rotation = std::atoi(std::getenv("GRAINS_ROTATION")) != 0;
                GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
                const auto t0 = std::chrono::steady_clock::now();
                const grains_test::PileRun run = grains_test::run_pile(solver, shape, n, r, dt, max_s,
                                                                       seed0 + uint64_t(k), preset.angle_deg + 5);
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                angles.push_back(run.angle_deg);
                steep_total += run.steep_asleep_max;
                std::printf("  %s %s seed %d: %.1f deg, peak %.3f m, %zu grains, settled %.2f s, asleep beyond "
                            "%.0f deg: %zu (t %.2f s); %.1f s wall\n",
                            preset.name.c_str(), shape.name().c_str(), int(seed0) + k, run.angle_deg, run.peak,
                            run.grains, run.settled_s, preset.angle_deg + 5, run.steep_asleep_max,
                            run.steep_asleep_at, wall);
                if (!png.empty() && k == 0) {
                    const std::string base = png + "/pile_" + preset.name + "_" + shape.name();
                    grains_test::splat_grains(base + ".png", solver.positions(), solver.radii(), 2);
                    if (FILE* f = std::fopen((base + ".xyz").c_str(), "w")) {  // positions, asleep flag
                        for (size_t i = 0; i < solver.size(); ++i)
                            std::fprintf(f, "%.6f %.6f %.6f %d\n", solver.positions()[i].x, solver.positions()[i].y,
                                         solver.positions()[i].z, int(solver.asleep()[i]));
                        std::fclose(f);
                    }
                }
            }
            double m = 0, v = 0;
            for (double a : angles) m += a;
            m /= double(angles.size());
            for (double a : angles) v += (a - m) * (a - m);
            const double sd = angles.size() > 1 ? std::sqrt(v / double(angles.size() - 1)) : 0.0;
            std::printf("%s %s: %.2f +- %.2f deg (SE over %d seeds; SD %.2f), target %.1f; asleep beyond %.0f deg: "
                        "%zu in all\n",
                        preset.name.c_str(), shape.name().c_str(), m, sd / std::sqrt(double(angles.size())), seeds,
                        sd, preset.angle_deg, preset.angle_deg + 5, steep_total);
        }
    }
    return 0;
}
