// The repose-angle survey behind tests/plugin_grains/test_pile.cpp's
// calibration: pours piles at several friction values and prints each pile's
// flank angle, and the mean and standard error over seeds, beside atan(mu).
// test_pile.cpp's model: rotation=1 stacking=0 rolling=mu (rolling
// resistance equal to the friction). mu and rolling take lists / "mu".
#include "../tests/plugin_grains/grain_scenes.h"
#include "harness/harness.h"
#include "snowfx/common/constants.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

using namespace snowfx::plugin::grains;

SNOWFX_BENCHMARK("survey_plugin_grains_pile", Kind::survey,
                 "Repose angle of poured piles against friction (the calibration behind tests/plugin_grains/test_pile.cpp): flank angle per pile, mean and SE over seeds, beside atan(mu).",
                 {{"mu", "0.2 0.5 1.0", "friction values, space-separated"},
                  {"seeds", "3", "piles per friction value"},
                  {"n", "1000", "grains per pile"},
                  {"iterations", "8", "solver iterations per substep"},
                  {"stacking", "0.3", "stacking"},
                  {"dt", "0.0025", "substep, s"},
                  {"seed0", "100", "first seed"},
                  {"damping", "1", "damping, 1/s"},
                  {"sleep", "0", "sleep velocity, m/s (0: no sleeping)"},
                  {"rotation", "0", "1: grains rotate"},
                  {"jacobi", "0", "1: Jacobi instead of Gauss-Seidel"},
                  {"rolling", "0.1", "rolling resistance, or mu (equal to the friction)"},
                  {"cohesion", "0", "cohesion"},
                  {"kinetic", "", "kinetic friction (default: equal to mu; at most mu)"}});

int run(snowfx::bench::Run& b) {
    std::istringstream mus(b.text("mu"));
    const int seeds = int(b.integer("seeds"));
    const int n = int(b.integer("n"));
    const int iterations = int(b.integer("iterations"));
    const float stacking = float(b.number("stacking"));
    const float dt = float(b.number("dt"));
    const uint64_t seed0 = uint64_t(int(b.integer("seed0")));
    float mu;
    while (mus >> mu) {
        std::vector<double> a;
        for (int k = 0; k < seeds; ++k) {
            SolverSettings s;
            s.static_friction = s.kinetic_friction = mu;
            s.damping = float(b.number("damping"));
            s.sleep_velocity = float(b.number("sleep"));
            s.iterations = iterations;
            s.stacking = stacking;
            s.rotation = b.text("rotation") != "0";
            s.gauss_seidel = b.text("jacobi") == "0";
            const std::string rolling = b.text("rolling");
            s.rolling_resistance = rolling == "mu" ? mu : float(std::atof(rolling.c_str()));
            s.cohesion = float(b.number("cohesion"));
            const std::string kinetic = b.text("kinetic");
            if (!kinetic.empty()) s.kinetic_friction = std::min(mu, float(std::atof(kinetic.c_str())));
            GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
            grains_test::pour_pile(solver, n, 0.01f, dt, 0.5f, seed0 + uint64_t(k));
            auto p = grains_test::pile_angle(solver.positions(), 0.01f);
            a.push_back(p.mean_deg);
            std::printf("  mu %.2f seed %d: %.1f +- %.1f deg (peak %.3f m)\n", mu, k, p.mean_deg, p.stderr_deg, p.peak);
        }
        double m = 0, v = 0;
        for (double x : a) m += x;
        m /= double(a.size());
        for (double x : a) v += (x - m) * (x - m);
        double se = a.size() > 1 ? std::sqrt(v / double(a.size() - 1) / double(a.size())) : 0.0;
        std::printf("mu %.2f: %.2f +- %.2f deg (SE over %d seeds), atan(mu) %.1f\n", mu, m, se, seeds,
                    std::atan(mu) * 180 / snowfx::common::kPi);
        b.figure("mu " + std::to_string(mu).substr(0, 4) + ": flank angle (mean over seeds)", m, "deg");
        b.figure("mu " + std::to_string(mu).substr(0, 4) + ": its standard error", se, "deg");
    }
    return 0;
}
