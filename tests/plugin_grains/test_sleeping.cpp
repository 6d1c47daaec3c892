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
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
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

namespace {

// A sleeper of radius kR resting on the ground y = 0 at `at` (asleep after
// sleep_time + 0.1 s alone); returns the solver.
GrainSolver sleeper_on_ground(const SolverSettings& s, const glm::vec3& at) {
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    solver.add_grain(glm::vec3(at.x, kR, at.z), kR);
    for (int k = 0; k < int((s.sleep_time + 0.1f) / kDefaultDt); ++k) solver.substep(kDefaultDt);
    return solver;
}

}  // namespace

// The wake rule's hysteresis: a grain set down at rest on a sleeping bed
// (in the pocket of four sleepers) counts as moving for its first substep
// only; while it settles inside its sleep ball it wakes none of the bed, and
// it falls asleep itself. At the origin and 1e4 m out. The old rule (wake
// every sleeper within reach of an awake grain) woke the four every substep
// until the newcomer slept.
TEST(GrainSleeping, AGrainSettlingOnSleepersWakesNone) {
    const SolverSettings s = default_settings();
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1e4f, 0.0f, -1e4f)}) {
        GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
        const float pitch = 2.02f * kR;
        for (int i = 0; i < 2; ++i)
            for (int k = 0; k < 2; ++k) solver.add_grain(at + glm::vec3(pitch * i, kR, pitch * k), kR);
        SubstepStats st;
        for (int k = 0; k < int((s.sleep_time + 0.1f) / kDefaultDt); ++k) st = solver.substep(kDefaultDt);
        ASSERT_EQ(st.sleeping, 4u) << "the bed did not fall asleep";
        // In the pocket, touching all four: height above the bed's centres
        // sqrt((2r)² - (pitch/√2)²).
        const float h = std::sqrt(4 * kR * kR - 0.5f * pitch * pitch);
        solver.add_grain(at + glm::vec3(0.5f * pitch, kR + h, 0.5f * pitch), kR);
        solver.substep(kDefaultDt);
        size_t woken = 0;
        bool slept = false;
        int k = 0;
        for (; k < int((s.sleep_time + 0.1f) / kDefaultDt) && !slept; ++k) {
            st = solver.substep(kDefaultDt);
            woken += st.woken;
            slept = solver.asleep()[4] != 0;
        }
        EXPECT_TRUE(slept) << "the newcomer never slept (at " << at.x << ")";
        EXPECT_EQ(woken, 0u) << "a grain settling in its ball woke the bed over " << k << " substeps (at " << at.x
                             << ")";
        for (int i = 0; i < 4; ++i) EXPECT_TRUE(solver.asleep()[i]) << "bed grain " << i;
    }
}

// A sleeper loaded by a moving neighbour wakes: a grain falling onto it,
// at the origin and 1e4 m out (the fall is vertical, which floats resolve
// there).
TEST(GrainSleeping, ASleeperAGrainLandsOnWakes) {
    const SolverSettings s = default_settings();
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1e4f, 0.0f, -1e4f)}) {
        GrainSolver solver = sleeper_on_ground(s, at);
        ASSERT_TRUE(solver.asleep()[0]) << "the sleeper did not fall asleep";
        solver.add_grain(glm::vec3(at.x, 4 * kR, at.z), kR, glm::vec3(0, -0.5f, 0));
        bool woke = false;
        for (int k = 0; k < int(0.1f / kDefaultDt); ++k) woke = woke || solver.substep(kDefaultDt).woken > 0;
        EXPECT_TRUE(woke) << "a grain landing on the sleeper did not wake it (at " << at.x << ")";
    }
}

// The counterpart: a sleeper nothing loads stays asleep. A grain slides
// past it along the ground on a track 2.45 radii from its centre: within
// neighbour reach (2.7 radii at the default cohesion range), so the sleeper
// takes part in the substeps, beyond contact (2) and cohesion's reach (2.2).
// Along x, -z and a diagonal, at the origin and 1e4 m out. The sleeper must
// be asleep after every substep and must not move (a woken grain that its
// neighbours do not push sleeps again where it lay).
TEST(GrainSleeping, AnUndisturbedSleeperStaysAsleep) {
    const SolverSettings s = default_settings();
    const glm::vec3 dirs[] = {glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::normalize(glm::vec3(1, 0, 1))};
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1e4f, 0.0f, -1e4f)})
        for (const glm::vec3& dir : dirs) {
            GrainSolver solver = sleeper_on_ground(s, at);
            ASSERT_TRUE(solver.asleep()[0]) << "the sleeper did not fall asleep";
            const glm::vec3 start = solver.positions()[0];
            const glm::vec3 side = glm::normalize(glm::cross(dir, glm::vec3(0, 1, 0)));
            // 0.8 m/s: friction (mu_k g) stops it after about 11 radii.
            solver.add_grain(start - 4.0f * kR * dir + 2.45f * kR * side, kR, 0.8f * dir);
            size_t most_active = 0;
            bool always_asleep = true;
            for (int k = 0; k < int(0.1f / kDefaultDt); ++k) {
                most_active = std::max(most_active, solver.substep(kDefaultDt).active);
                always_asleep = always_asleep && solver.asleep()[0];
            }
            const glm::vec3 passed = solver.positions()[1] - start;
            EXPECT_GT(glm::dot(passed, dir), 2.0f * kR) << "the slider did not pass the sleeper";
            EXPECT_EQ(most_active, 2u) << "the sleeper never took part: the test tests nothing";
            EXPECT_TRUE(always_asleep) << "an undisturbed sleeper woke and moved on (dir " << dir.x << " " << dir.z
                                       << ", at " << at.x << ")";
            EXPECT_EQ(glm::length(solver.positions()[0] - start), 0.0f) << "the sleeper moved (dir " << dir.x << " "
                                                                         << dir.z << ", at " << at.x << ")";
        }
}

// The sleepers' bookkeeping runs in parallel (SleeperIndex::gather_around,
// the sorted cell keys and awake list): a sleeping bed of 1600 grains with
// a shower of 400 grains landing on it, woken and falling asleep again, ends
// bit-identical on 1, 2 and 4 threads (positions and sleep flags), at the
// origin and 1e4 m out. 400 awake cells are more than one parallel chunk.
TEST(GrainSleeping, SleeperBookkeepingIsTheSameOnAnyThreadCount) {
    const SolverSettings s = default_settings();
    for (const glm::vec3& at : {glm::vec3(0.0f), glm::vec3(1e4f, 0.0f, -1e4f)}) {
        auto run = [&](int threads) {
            tbb::task_arena arena(threads);
            std::pair<std::vector<glm::vec3>, std::vector<uint8_t>> out;
            arena.execute([&] {
                GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
                for (int i = 0; i < 40; ++i)
                    for (int k = 0; k < 40; ++k) solver.add_grain(at + glm::vec3(2.1f * kR * i, kR, 2.1f * kR * k), kR);
                for (int k = 0; k < int((s.sleep_time + 0.05f) / kDefaultDt); ++k) solver.substep(kDefaultDt);
                std::mt19937 rng(7);
                std::uniform_real_distribution<float> u(0.0f, 1.0f);
                for (int i = 0; i < 20; ++i)
                    for (int k = 0; k < 20; ++k)
                        solver.add_grain(at + glm::vec3(4.2f * kR * (i + u(rng)), 3 * kR + 4 * kR * u(rng),
                                                        4.2f * kR * (k + u(rng))),
                                         kR);
                for (int k = 0; k < int(0.4f / kDefaultDt); ++k) solver.substep(kDefaultDt);
                out = {solver.positions(), solver.asleep()};
            });
            return out;
        };
        const auto one = run(1), two = run(2), four = run(4);
        ASSERT_EQ(one.first.size(), two.first.size());
        EXPECT_EQ(0, std::memcmp(one.first.data(), two.first.data(), one.first.size() * sizeof(glm::vec3)))
            << "1 vs 2 threads (at " << at.x << ")";
        EXPECT_EQ(0, std::memcmp(one.first.data(), four.first.data(), one.first.size() * sizeof(glm::vec3)))
            << "1 vs 4 threads (at " << at.x << ")";
        EXPECT_EQ(one.second, two.second);
        EXPECT_EQ(one.second, four.second);
        size_t asleep = 0;
        for (uint8_t a : one.second) asleep += a;
        EXPECT_GT(asleep, 0u) << "nothing slept: the bookkeeping was not exercised";
    }
}
