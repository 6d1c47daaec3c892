// Sleeping at the generator's defaults (grains/pbd_solver.h finish(),
// grains/sleeper_index.h): a grain falls asleep only after it has stayed
// put for sleep_time, so a grain on a slope steeper than its friction holds
// slides on instead of freezing where it started; sleepers far from every
// awake grain take no part in a substep.
#include "grains/grains_generator.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"
#include "grains/sleeper_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>

using namespace snowfx::plugin::grains;

namespace {

constexpr float kR = 0.005f;

// A plane tilted by `deg` towards `downhill` (a horizontal unit vector)
// through `at`; a grain of radius kR resting on it at `at`, at rest.
struct OnSlope {
    GrainSolver solver;
    glm::vec3 start;
    OnSlope(const SolverSettings& s, float deg, const glm::vec3& downhill, const glm::vec3& at)
        : solver(s, plane(deg, downhill, at)) {
        start = at + kR * normal(deg, downhill);
        solver.add_grain(start, kR);
    }
    static glm::vec3 normal(float deg, const glm::vec3& downhill) {
        const float a = glm::radians(deg);
        return std::sin(a) * downhill + std::cos(a) * glm::vec3(0, 1, 0);
    }
    static std::shared_ptr<PlaneSdf> plane(float deg, const glm::vec3& downhill, const glm::vec3& at) {
        const glm::vec3 n = normal(deg, downhill);
        return std::make_shared<PlaneSdf>(n, glm::dot(n, at));
    }
};

// Steps for `seconds` and reports whether the grain was ever asleep.
bool ever_asleep(GrainSolver& s, float seconds) {
    bool slept = false;
    for (int k = 0; k < int(seconds / kDefaultDt); ++k) {
        s.substep(kDefaultDt);
        slept = slept || s.asleep()[0];
    }
    return slept;
}

}  // namespace

// Over slopes below and above atan(μs) (35° for the default preset's μs
// 0.7), downhill along x, -z and a diagonal, at the origin and 1 km away: a
// held grain sleeps within sleep_time + 0.1 s; a grain that slides never
// sleeps (and has slid). The old rule (sleep_time 0: asleep as soon as
// slower than sleep_threshold) froze a grain starting from rest on a slope
// 5° too steep at its first substep.
TEST(GrainSleeping, NoGrainSleepsOnASlopeItCannotHold) {
    const SolverSettings s = default_settings();
    const float hold_deg = glm::degrees(std::atan(s.static_friction));
    const glm::vec3 dirs[] = {glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::normalize(glm::vec3(1, 0, 1))};
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1000.0f, -20.0f, 300.0f)})
        for (const glm::vec3& dir : dirs) {
            for (float deg : {0.0f, 15.0f, hold_deg - 5}) {
                OnSlope g(s, deg, dir, at);
                EXPECT_TRUE(ever_asleep(g.solver, s.sleep_time + 0.1f)) << deg << " deg: a held grain never slept";
                EXPECT_LT(glm::length(g.solver.positions()[0] - g.start), 0.1f * kR) << deg << " deg";
            }
            for (float deg : {hold_deg + 5, 50.0f, 70.0f}) {
                OnSlope g(s, deg, dir, at);
                EXPECT_FALSE(ever_asleep(g.solver, 0.5f)) << deg << " deg: asleep on a slope steeper than "
                                                          << hold_deg << " deg";
                EXPECT_GT(glm::dot(g.solver.positions()[0] - g.start, dir), 10 * kR) << deg << " deg: did not slide";
                if (deg != hold_deg + 5 || at != glm::vec3(0.0f)) continue;
                // The old rule (sleep_time 0) froze this one: its first
                // substep moves it (g sin θ - μk g cos θ) dt² = 7.8 µm,
                // under sleep_threshold dt = 10 µm.
                SolverSettings old = s;
                old.sleep_time = 0;
                OnSlope o(old, deg, dir, at);
                EXPECT_TRUE(ever_asleep(o.solver, 0.01f)) << "the case this test is for";
            }
        }
}

// The index finds exactly the sleepers of a cell after inserts and erases,
// wherever the points are (negative coordinates, far away).
TEST(GrainSleeping, SleeperIndexGathersExactlyTheCellsSleepers) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (glm::vec3 centre : {glm::vec3(0.0f), glm::vec3(-2000.0f, 50.0f, 1e4f)}) {
        SleeperIndex index;
        index.reset(0.03f);
        std::vector<glm::vec3> x(2000);
        for (auto& p : x) p = centre + 0.2f * glm::vec3(u(rng), u(rng), u(rng));
        for (uint32_t i = 0; i < x.size(); ++i) index.insert(i, x[i]);
        std::set<uint32_t> kept;
        for (uint32_t i = 0; i < x.size(); ++i)
            if (i % 3 == 0) index.erase(i, x[i]);
            else kept.insert(i);
        EXPECT_EQ(index.size(), kept.size());
        std::set<uint64_t> keys;
        for (uint32_t i : kept) keys.insert(index.key(x[i]));
        size_t found = 0;
        for (uint64_t k : keys) {
            std::vector<uint32_t> got;
            index.gather(k, got);
            for (uint32_t i : got) {
                EXPECT_TRUE(kept.count(i)) << "an erased grain is still indexed";
                EXPECT_EQ(index.key(x[i]), k) << "grain " << i << " in another cell";
            }
            found += got.size();
        }
        EXPECT_EQ(found, kept.size());
    }
}

// A bed of 900 sleeping grains: a grain falling 1 m away makes a substep of
// one active grain; one falling onto the bed's middle involves only the
// sleepers near it. Asleep regions cost nothing.
TEST(GrainSleeping, SleepersFarFromAwakeGrainsTakeNoPart) {
    const SolverSettings s = default_settings();
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    for (int i = 0; i < 30; ++i)
        for (int k = 0; k < 30; ++k) solver.add_grain(glm::vec3(2.2f * kR * i, kR, 2.2f * kR * k), kR);
    SubstepStats st;
    for (int k = 0; k < int((s.sleep_time + 0.1f) / kDefaultDt); ++k) st = solver.substep(kDefaultDt);
    ASSERT_EQ(st.sleeping, solver.size()) << "the bed did not fall asleep";
    solver.add_grain(glm::vec3(1.0f, 0.5f, 1.0f), kR);
    st = solver.substep(kDefaultDt);
    EXPECT_EQ(st.active, 1u) << "sleepers 1 m away took part";
    const float mid = 2.2f * kR * 15;
    solver.add_grain(glm::vec3(mid, 4 * kR, mid), kR);
    st = solver.substep(kDefaultDt);
    EXPECT_GE(st.active, 3u) << "the bed under the falling grain must be an obstacle";
    EXPECT_LT(st.active, 100u) << "far sleepers took part";
}
