// The repose-angle survey behind tests/plugin_grains/test_pile.cpp's
// calibration: pours piles at several friction values and prints each pile's
// flank angle, and the mean and standard error over seeds, beside atan(mu).
// test_pile.cpp's model: GRAINS_SURVEY_ROTATION=1 GRAINS_SURVEY_STACKING=0
// GRAINS_SURVEY_ROLLING=mu (rolling resistance equal to the friction).
// Usage (environment): GRAINS_SURVEY_MU="0.2 0.5 1" GRAINS_SURVEY_SEEDS=4
//   GRAINS_SURVEY_N=1000 [GRAINS_SURVEY_ITERATIONS=8 GRAINS_SURVEY_STACKING=0.3
//   GRAINS_SURVEY_SEED0=100 GRAINS_SURVEY_ROLLING=0.1 GRAINS_SURVEY_COHESION=0
//   GRAINS_SURVEY_KINETIC=mu GRAINS_SURVEY_JACOBI=0 GRAINS_SURVEY_DT=0.0025
//   GRAINS_SURVEY_DAMPING=1 GRAINS_SURVEY_SLEEP=0 GRAINS_SURVEY_ROTATION=0] bench_plugin_grains_pile
#include "../tests/plugin_grains/grain_scenes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

using namespace snowfx::plugin::grains;

int main() {
    auto env = [](const char* name, const char* def) {
        const char* v = std::getenv(name);
        return std::string(v ? v : def);
    };
    std::istringstream mus(env("GRAINS_SURVEY_MU", "0.2 0.5 1.0"));
    const int seeds = std::atoi(env("GRAINS_SURVEY_SEEDS", "3").c_str());
    const int n = std::atoi(env("GRAINS_SURVEY_N", "1000").c_str());
    const int iterations = std::atoi(env("GRAINS_SURVEY_ITERATIONS", "8").c_str());
    const float stacking = float(std::atof(env("GRAINS_SURVEY_STACKING", "0.3").c_str()));
    const float dt = float(std::atof(env("GRAINS_SURVEY_DT", "0.0025").c_str()));
    const uint64_t seed0 = uint64_t(std::atoi(env("GRAINS_SURVEY_SEED0", "100").c_str()));
    float mu;
    while (mus >> mu) {
        std::vector<double> a;
        for (int k = 0; k < seeds; ++k) {
            SolverSettings s;
            s.static_friction = s.kinetic_friction = mu;
            s.damping = float(std::atof(env("GRAINS_SURVEY_DAMPING", "1").c_str()));
            s.sleep_velocity = float(std::atof(env("GRAINS_SURVEY_SLEEP", "0").c_str()));
            s.iterations = iterations;
            s.stacking = stacking;
            s.rotation = env("GRAINS_SURVEY_ROTATION", "0") != "0";
            s.gauss_seidel = env("GRAINS_SURVEY_JACOBI", "0") == "0";
            const std::string rolling = env("GRAINS_SURVEY_ROLLING", "0.1");
            s.rolling_resistance = rolling == "mu" ? mu : float(std::atof(rolling.c_str()));
            s.cohesion = float(std::atof(env("GRAINS_SURVEY_COHESION", "0").c_str()));
            const std::string kinetic = env("GRAINS_SURVEY_KINETIC", "");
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
                    std::atan(mu) * 180 / M_PI);
        std::fflush(stdout);
    }
    return 0;
}
