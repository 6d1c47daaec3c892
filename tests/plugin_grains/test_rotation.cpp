// Grain rotation in the Gauss–Seidel solver (pbd_gauss_seidel.cpp): friction
// acts at the contact points and turns the grains (solid spheres,
// I = 2/5 m r²), and rolling resistance limits the relative rotation of a
// contact. Checked against rigid-body results for a ball:
//   - thrown sliding along the ground, friction slows it and spins it up
//     until it rolls without slipping: v = 5/7 v0, ω r = v (the angular
//     momentum about the contact point is conserved);
//   - on a slope with no rolling resistance it rolls down without slipping
//     at a = 5/7 g sin θ (tan θ < 7/2 μ); with μr > tan θ it stays;
//   - an off-centre impact conserves angular momentum (the pair's friction
//     impulses are equal and opposite).
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kG = 9.81f;

std::shared_ptr<PlaneSdf> slope(float deg) {
    const float a = glm::radians(deg);
    return std::make_shared<PlaneSdf>(glm::vec3(std::sin(a), std::cos(a), 0), 0.0f);
}

}  // namespace

TEST(GrainRotation, SlidingBallEndsRollingAtFiveSevenths) {
    SolverSettings s;
    s.rotation = true;
    s.static_friction = s.kinetic_friction = 0.3f, s.rolling_resistance = 0, s.damping = 0;
    GrainSolver solver(s, slope(0));
    const float r = 0.01f, v0 = 1.0f, dt = 1.0f / 1000;
    solver.add_grain({0, r, 0}, r, {v0, 0, 0});
    // Slipping ends at t = 2 v0 / (7 μ g) = 0.097 s.
    for (int k = 0; k < 300; ++k) solver.substep(dt);
    const glm::vec3 v = solver.velocities()[0], w = solver.angular_velocities()[0];
    std::printf("v %.4f m/s (5/7 v0 = %.4f), -w_z r %.4f m/s\n", v.x, 5.0 / 7 * v0, -w.z * r);
    // Kinetic friction decelerates by μ g per substep exactly; the slip
    // ends within one substep (μ g dt = 3 mm/s, 0.4 % of v).
    EXPECT_NEAR(v.x, 5.0 / 7 * v0, 0.005 * v0);
    EXPECT_NEAR(-w.z * r, v.x, 1e-3 * v0) << "rolling without slipping";
    EXPECT_NEAR(w.x, 0, 1e-6);
    EXPECT_NEAR(w.y, 0, 1e-6);
}

TEST(GrainRotation, BallRollsDownASlopeAtFiveSeventhsGSinUnlessRollingResistanceHoldsIt) {
    const float r = 0.01f, dt = 1.0f / 1000, deg = 20, a = glm::radians(deg);
    const glm::vec3 n(std::sin(a), std::cos(a), 0), down(std::cos(a), -std::sin(a), 0);
    const int steps = 200;
    for (float mu_r : {0.0f, 0.5f}) {
        SolverSettings s;
    s.rotation = true;
        s.static_friction = s.kinetic_friction = 0.5f, s.rolling_resistance = mu_r, s.damping = 0;
        GrainSolver solver(s, slope(deg));
        solver.add_grain(n * r, r);
        for (int k = 0; k < steps; ++k) solver.substep(dt);
        const double rolled = glm::dot(solver.positions()[0], down);
        if (mu_r == 0) {
            // Symplectic Euler: a dt² n(n+1)/2.
            const double expected = 5.0 / 7 * kG * std::sin(a) * dt * dt * steps * (steps + 1.0) / 2;
            std::printf("rolled %.5f m, 5/7 g sin: %.5f m\n", rolled, expected);
            EXPECT_NEAR(rolled, expected, 0.01 * expected);
            const glm::vec3 v = solver.velocities()[0], w = solver.angular_velocities()[0];
            EXPECT_NEAR(-w.z * r, glm::dot(v, down), 0.01 * glm::dot(v, down)) << "rolling without slipping";
        } else {
            EXPECT_LT(std::abs(rolled), 1e-3 * r) << "tan 20 deg < mu_r 0.5: the ball must stay";
        }
    }
}

// No gravity, no host: a grain hits a resting one off-centre (impact
// parameter r); friction at the contact turns both. The angular momentum
// about the origin, Σ m x × v + I ω, is what it was before the impact up to
// the time discretisation of the collision (the normals are taken at the
// predicted positions): the error falls with dt (1.4 % at 1 ms, 0.16 % at
// 0.1 ms; frictionless 2.2 % and 0.2 %), where an imbalance of the friction
// torques would stay a fixed fraction of the impulse.
namespace {

struct Impact {
    double error, spin, L;  // |L after - L before|, Σ |I ω| after, |L before|
};

Impact off_centre_impact(float dt) {
    SolverSettings s;
    s.rotation = true;
    s.gravity = glm::vec3(0.0f);
    s.static_friction = s.kinetic_friction = 0.5f, s.rolling_resistance = 0.1f, s.damping = 0;
    GrainSolver solver(s, nullptr);
    const float r = 0.01f;
    solver.add_grain({-3 * r, r, 0}, r, {1, 0, 0});
    solver.add_grain({0, 0, 0}, r);
    // Equal masses m = 1: L = Σ x × v + (2/5) r² ω.
    auto momentum = [&](double* spin) {
        glm::dvec3 L(0.0);
        *spin = 0;
        for (size_t i = 0; i < solver.size(); ++i) {
            const glm::dvec3 o = 0.4 * double(r) * r * glm::dvec3(solver.angular_velocities()[i]);
            L += glm::cross(glm::dvec3(solver.positions()[i]), glm::dvec3(solver.velocities()[i])) + o;
            *spin += glm::length(o);
        }
        return L;
    };
    Impact out;
    const glm::dvec3 before = momentum(&out.spin);
    for (int k = 0; k < int(0.06f / dt); ++k) solver.substep(dt);
    const glm::dvec3 after = momentum(&out.spin);
    EXPECT_GT(solver.positions()[1].x, r) << "the grains must have collided";
    out.error = glm::length(after - before), out.L = glm::length(before);
    return out;
}

}  // namespace

TEST(GrainRotation, OffCentreImpactConservesAngularMomentum) {
    const Impact coarse = off_centre_impact(1e-3f), fine = off_centre_impact(1e-4f);
    std::printf("|dL| / |L|: %.3g at dt 1 ms, %.3g at 0.1 ms; spin %.3g of |L|\n", coarse.error / coarse.L,
                fine.error / fine.L, fine.spin / fine.L);
    ASSERT_GT(fine.spin, 0.05 * fine.L) << "friction must turn the grains";
    EXPECT_LT(fine.error, 0.25 * coarse.error) << "the error must fall with dt (first order)";
    EXPECT_LT(fine.error, 3e-3 * fine.L);
}
