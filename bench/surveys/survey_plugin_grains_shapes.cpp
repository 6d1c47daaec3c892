// The pile-angle survey behind docs/grains-piles.md: piles of each repose preset
// from several initial shapes (a poured stream, steep cones, a collapsing
// column; tests/plugin_grains/pile_shapes.h), settled at the generator's
// defaults until the grains sleep. Prints per pile the flank angle, the
// settle time and the most surface grains asleep on a slope steeper than the
// preset's angle + 5 deg; per preset and shape the mean and standard error
// over seeds.
// Options override the preset's settings for surveys (unset: the preset's).
#include "../tests/plugin_grains/pile_shapes.h"
#include "../tests/plugin_grains/splat_png.h"
#include "grains/grains_generator.h"
#include "grains/repose.h"
#include "harness/harness.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

using namespace snowfx::plugin::grains;

SNOWFX_BENCHMARK("survey_plugin_grains_shapes", Kind::survey,
                 "Pile angle of each repose preset from several initial shapes (pour, steep cones, a collapsing column) at the generator's defaults: per pile and per preset and shape, mean and SE over seeds.",
                 {{"presets", "coarse granular fine", "repose presets, space-separated"},
                  {"shapes", "pour cone68 cone80 column10", "initial shapes (tests/plugin_grains/pile_shapes.h)"},
                  {"seeds", "5", "piles per preset and shape"},
                  {"seed0", "1", "first seed"},
                  {"n", "1000", "grains per pile"},
                  {"max_s", "4", "longest settle, simulated seconds"},
                  {"threads", "1", "oneTBB threads"},
                  {"png", "", "folder for a side splat (PNG) and positions (.xyz) of seed 0's piles"},
                  {"mu", "", "static friction"},
                  {"muk", "", "kinetic friction"},
                  {"mur", "", "rolling resistance"},
                  {"cohesion", "", "cohesion"},
                  {"stacking", "", "stacking"},
                  {"iterations", "", "solver iterations"},
                  {"sleep", "", "sleep velocity, m/s"},
                  {"sleep_time", "", "sleep time, s"},
                  {"rotation", "", "1: grains rotate"},
                  {"damping", "", "damping, 1/s"},
                  {"max_slope", "", "the slope limit, degrees (0: none)"},
                  {"slide_mu", "", "sliding friction of the failing layer"},
                  {"slide_damping", "", "damping of the failing layer"},
                  {"sleep_steep", "", "0/1: grains may sleep on over-steep slopes"},
                  {"slide_depth", "", "failing layer depth, grains"},
                  {"slide_cohesion", "", "0/1: cohesion in the failing layer"},
                  {"avalanche", "", "the avalanche projection's angle, degrees (0: off); 'preset': the preset's"},
                  {"av_cell", "", "the projection's column width, largest radii"},
                  {"av_baseline", "", "columns over which the projection measures a slope"},
                  {"av_every", "", "substeps between projections"},
                  {"av_deposit", "", "0/1: a moved grain is deposited asleep"}});

namespace {

void override_float(const snowfx::bench::Run& b, const char* name, float& v) {
    if (b.given(name)) v = float(b.number(name));
}

}  // namespace

int run(snowfx::bench::Run& b) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                size_t(int(b.integer("threads"))));
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    const int seeds = int(b.integer("seeds"));
    const uint64_t seed0 = uint64_t(int(b.integer("seed0")));
    const int n = int(b.integer("n"));
    const float max_s = float(b.number("max_s"));
    const float r = 0.01f, dt = kDefaultDt;
    const std::string png = b.text("png");
    for (const std::string& preset_name : b.words("presets")) {
        const ReposePreset& preset = repose_preset(preset_name);
        for (const std::string& shape_name : b.words("shapes")) {
            grains_test::PileShape shape;
            if (!grains_test::parse_shape(shape_name, shape)) {
                throw snowfx::bench::Error("option shapes: unknown shape \"" + shape_name + "\"");
            }
            std::vector<double> angles;
            size_t steep_total = 0;
            for (int k = 0; k < seeds; ++k) {
                SolverSettings s = default_settings();
                apply(preset, s);
                override_float(b, "mu", s.static_friction);
                override_float(b, "muk", s.kinetic_friction);
                override_float(b, "mur", s.rolling_resistance);
                override_float(b, "cohesion", s.cohesion);
                override_float(b, "stacking", s.stacking);
                override_float(b, "sleep", s.sleep_velocity);
                override_float(b, "sleep_time", s.sleep_time);
                override_float(b, "damping", s.damping);
                float slope_deg = glm::degrees(s.max_slope);
                override_float(b, "max_slope", slope_deg);  // degrees, 0: no limit (the default)
                s.max_slope = glm::radians(slope_deg);
                override_float(b, "slide_mu", s.slide_friction);
                override_float(b, "slide_damping", s.slide_damping);
                if (b.given("sleep_steep")) s.sleep_on_steep = b.integer("sleep_steep") != 0;
                if (b.given("slide_depth")) s.slide_depth = int(b.integer("slide_depth"));
                if (b.given("slide_cohesion")) s.slide_cohesion = b.integer("slide_cohesion") != 0;
                if (b.given("avalanche")) {
                    const std::string a = b.text("avalanche");
                    s.avalanche_angle = glm::radians(a == "preset" ? float(preset.angle_deg) : std::stof(a));
                }
                override_float(b, "av_cell", s.avalanche_cell);
                if (b.given("av_baseline")) s.avalanche_baseline = int(b.integer("av_baseline"));
                if (b.given("av_every")) s.avalanche_every = int(b.integer("av_every"));
                if (b.given("av_deposit")) s.avalanche_deposit = b.integer("av_deposit") != 0;
                if (b.given("iterations")) s.iterations = int(b.integer("iterations"));
                if (b.given("rotation")) s.rotation = b.integer("rotation") != 0;
                GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
                const auto t0 = snowfx::bench::Clock::now();
                const grains_test::PileRun run = grains_test::run_pile(solver, shape, n, r, dt, max_s,
                                                                       seed0 + uint64_t(k), preset.angle_deg + 5);
                const double wall = snowfx::bench::seconds_since(t0);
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
            b.figure(preset.name + " " + shape.name() + ": flank angle (mean over seeds)", m, "deg");
            b.figure(preset.name + " " + shape.name() + ": its standard error", sd / std::sqrt(double(angles.size())), "deg");
        }
    }
    return 0;
}
