// Checkpoints (GrainState, pbd_solver.h): a solver restored from a state
// taken mid-run continues bit-identically to the run it was taken from, so a
// long settle can be stopped and resumed (bench_plugin_grains checkpoint=FILE).
#include "abi/generator.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kDt = 1.0f / 400;
constexpr float kR = 0.005f;

std::shared_ptr<PlaneSdf> ground() { return std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f); }

// A block of grains dropped on the ground, with three grains of twice the
// radius far to the side that are removed at `remove_at`: afterwards the
// largest radius present is smaller than the largest ever added, which the
// stacking scale keeps (r_max).
void fill(GrainSolver& solver) {
    BoxSdf block({0, 0.08f, 0}, {0.04f, 0.04f, 0.04f});
    for (auto& g : seed_grains(block, {-0.04f, 0.04f, -0.04f}, {0.04f, 0.12f, 0.04f}, kR, 5))
        solver.add_grain(glm::vec3(g), g.w);
    for (int k = 0; k < 3; ++k) solver.add_grain({0.5f + 0.05f * float(k), 0.02f, 0}, 2 * kR);
    solver.relax_overlaps(2, 4);
}

void run(GrainSolver& solver, int from, int to, int remove_at) {
    for (int k = from; k < to; ++k) {
        if (k == remove_at) solver.remove_outside(glm::vec3(-0.2f), glm::vec3(0.2f));
        solver.substep(kDt);
    }
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_resume_identical(const SolverSettings& s, const char* model) {
    const int total = 120, cut = 60, remove_at = 30;
    GrainSolver straight(s, ground());
    fill(straight);
    run(straight, 0, total, remove_at);

    GrainSolver first(s, ground());
    fill(first);
    run(first, 0, cut, remove_at);
    GrainSolver resumed(s, ground());
    resumed.restore(first.state());
    run(resumed, cut, total, remove_at);

    // The run moved: grains fell, some sleep (otherwise the check is empty).
    size_t asleep = 0;
    for (uint8_t a : straight.asleep()) asleep += a;
    EXPECT_GT(asleep, 0u) << model;
    EXPECT_EQ(straight.size(), resumed.size()) << model;
    EXPECT_TRUE(same_bits(straight.positions(), resumed.positions())) << model << ": positions";
    EXPECT_TRUE(same_bits(straight.velocities(), resumed.velocities())) << model << ": velocities";
    EXPECT_TRUE(same_bits(straight.angular_velocities(), resumed.angular_velocities())) << model << ": omega";
    EXPECT_TRUE(same_bits(straight.asleep(), resumed.asleep())) << model << ": asleep";
}

}  // namespace

TEST(GrainCheckpoint, ResumedRunIsBitIdentical) {
    SolverSettings s;
    s.damping = 0.5f;
    s.sleep_velocity = 0.01f;
    s.cohesion = 0.1f;
    expect_resume_identical(s, "Gauss-Seidel");
    s.rotation = true;
    s.rolling_resistance = 0.3f;
    expect_resume_identical(s, "Gauss-Seidel with rotation");
    s.rotation = false;
    s.gauss_seidel = false;
    expect_resume_identical(s, "Jacobi");
}

TEST(GrainCheckpoint, InconsistentStateIsRejectedNamingTheField) {
    GrainSolver solver(SolverSettings{}, ground());
    fill(solver);
    auto message = [&](auto edit) {
        GrainState st = solver.state();
        edit(st);
        try {
            GrainSolver other(SolverSettings{}, ground());
            other.restore(st);
        } catch (const snowfx::plugin::InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("(no InvalidArgument thrown)");
    };
    EXPECT_NE(message([](GrainState& st) { st.v.pop_back(); }).find("one entry per grain"), std::string::npos);
    EXPECT_NE(message([](GrainState& st) { st.r[3] = -1; }).find("r[3]"), std::string::npos);
    EXPECT_NE(message([](GrainState& st) { st.x[2].y = NAN; }).find("grain 2"), std::string::npos);
    EXPECT_NE(message([](GrainState& st) { st.r_max = 0.001f; }).find("r_max"), std::string::npos);
}
