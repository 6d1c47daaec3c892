#include "grain_scenes.h"
#include "splat_png.h"

#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace snowfx::grains;

TEST(PileExperiment, Angles) {
    float omega = std::getenv("OMEGA") ? std::atof(std::getenv("OMEGA")) : 1.0f;
    int n = std::getenv("NG") ? std::atoi(std::getenv("NG")) : 800;
    int iters = std::getenv("IT") ? std::atoi(std::getenv("IT")) : 4;
    std::vector<float> mus = {0.0f, 0.3f, 0.6f, 1.0f};
    if (std::getenv("MUS")) {
        mus.clear();
        for (char* t = std::strtok(std::getenv("MUS"), ","); t; t = std::strtok(nullptr, ",")) mus.push_back(std::atof(t));
    }
    float stack = std::getenv("STACK") ? std::atof(std::getenv("STACK")) : 1.0f;
    for (float mu : mus) {
        SolverSettings s;
        s.static_friction = mu;
        s.kinetic_friction = mu;
        s.damping = 1.0f;
        s.relaxation = omega;
        s.iterations = iters;
        s.stacking = stack;
        auto ground = std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f);
        GrainSolver solver(s, ground);
        auto t0 = std::chrono::steady_clock::now();
        grains_test::pour_pile(solver, n, 0.01f, 1.0f / 400, 1.0f);
        double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        auto a = grains_test::pile_angle(solver.positions(), 0.01f);
        double ov = grains_test::worst_overlap_fraction(solver.positions(), solver.radii());
        std::printf("mu %.2f atan %.1f: angle %.2f +- %.2f peak %.3f overlap %.3f (%.1fs)\n", mu,
                    std::atan(mu) * 180 / M_PI, a.mean_deg, a.stderr_deg, a.peak, ov, sec);
        char name[256];
        std::snprintf(name, sizeof name, "%s/pile_mu%.1f.png", SNOWFX_TEST_TMP, mu);
        grains_test::splat_grains(name, solver.positions(), solver.radii(), 2);
    }
}
