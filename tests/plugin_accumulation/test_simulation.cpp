// The whole simulation: mass bookkeeping, determinism, one frame alone,
// thread-count independence and parameter validation.
#include "accumulation/simulation.h"
#include "accumulation/terrain.h"
#include "abi/generator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

using namespace snowfx::accumulation;

namespace {

TerrainSettings small_terrain() {
    TerrainSettings t;
    t.size = 4.0;
    t.resolution = 48;
    t.height = 0.6;
    t.frequency = 0.5;
    return t;
}

SimulationSettings small_settings() {
    SimulationSettings s;
    s.pool = 4000;
    s.spawn_height = 1.5;
    s.spawn_depth = 0.5;
    s.terminal_speed = 1.5;
    s.accumulation_rate = 0.02;
    s.stabilise_every = 2;
    return s;
}

void expect_same(const Simulation& a, const Simulation& b) {
    ASSERT_EQ(a.steps_done(), b.steps_done());
    EXPECT_TRUE(a.field().snow() == b.field().snow());
    EXPECT_TRUE(a.field().hits() == b.field().hits());
    const auto& pa = a.particles().pool();
    const auto& pb = b.particles().pool();
    bool same = pa.alive == pb.alive;
    for (size_t i = 0; same && i < pa.size(); ++i)
        same = pa.pos[i] == pb.pos[i] && pa.vel[i] == pb.vel[i];
    EXPECT_TRUE(same) << "particle states differ";
}

}  // namespace

TEST(Simulation, DepositedVolumeEqualsHeightsTimesCellArea) {
    for (bool stab : {false, true}) {
        SimulationSettings s = small_settings();
        s.stabilisation = stab;
        s.wind.enabled = stab;  // with stabilisation, exercise the wind drift too
        Simulation sim(s, make_perlin_terrain(small_terrain(), 3), 3);
        sim.advance_to(120);
        ASSERT_GT(sim.totals().deposits, 1000) << "too few deposits to test anything";
        const double deposited = double(sim.totals().deposits) * sim.particle_volume();
        EXPECT_NEAR(sim.field().snow_volume(), deposited, 1e-6 * deposited) << "stabilisation " << stab;
        EXPECT_EQ(sim.field().total_snow(), sim.totals().deposited_quanta);
        // Further stabilisation passes move snow and keep the volume.
        const int64_t before = sim.field().total_snow();
        const auto snow_before = sim.field().snow();
        for (int k = 0; k < 20; ++k) sim.stabilise();
        EXPECT_EQ(sim.field().total_snow(), before);
        if (stab) {
            EXPECT_FALSE(sim.field().snow() == snow_before) << "stabilisation moved nothing";
        }
    }
}

TEST(Simulation, RateGivesTheExpectedFlatDepth) {
    // Flat ground, no wind: after the sky has filled, depth grows at about
    // accumulation_rate. The rate is a steady-state estimate (it ignores the
    // step a particle waits before rebirth and the snow's own height), so allow 25 %.
    SimulationSettings s = small_settings();
    s.stabilisation = false;
    TerrainSettings t = small_terrain();
    t.height = 0;
    Simulation sim(s, make_perlin_terrain(t, 1), 1);
    const double dt = sim.dt();
    sim.advance_to(120);
    const double v0 = sim.field().snow_volume();
    sim.advance_to(240);
    const double area = (sim.field().x1() - sim.field().x0()) * (sim.field().z1() - sim.field().z0());
    const double rate = (sim.field().snow_volume() - v0) / area / (120 * dt);
    EXPECT_NEAR(rate, s.accumulation_rate, 0.25 * s.accumulation_rate);
}

TEST(Simulation, SameSeedSameResultDifferentSeedDifferent) {
    SimulationSettings s = small_settings();
    s.wind.enabled = true;
    Simulation a(s, make_perlin_terrain(small_terrain(), 9), 9);
    Simulation b(s, make_perlin_terrain(small_terrain(), 9), 9);
    Simulation c(s, make_perlin_terrain(small_terrain(), 9), 10);
    a.advance_to(60); b.advance_to(60); c.advance_to(60);
    expect_same(a, b);
    EXPECT_FALSE(a.field().snow() == c.field().snow());
}

TEST(Simulation, OneThreadAndTwoThreadsGiveIdenticalResults) {
    SimulationSettings s = small_settings();
    s.pool = 20000;
    s.wind.enabled = true;
    auto run = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        Simulation sim(s, make_perlin_terrain(small_terrain(), 5), 5);
        sim.advance_to(48);
        return sim;
    };
    const Simulation one = run(1);
    const Simulation two = run(2);
    ASSERT_GT(one.totals().deposits, 1000);
    expect_same(one, two);
}

TEST(Simulation, FrameComputedAloneEqualsFrameOfAFullRun) {
    const SimulationSettings s = small_settings();
    Simulation full(s, make_perlin_terrain(small_terrain(), 2), 2);
    for (int frame = 1; frame <= 10; ++frame) full.advance_to(full.steps_for_frame(frame, 24.0));
    Simulation alone(s, make_perlin_terrain(small_terrain(), 2), 2);
    alone.advance_to(alone.steps_for_frame(10, 24.0));
    expect_same(full, alone);
}

TEST(Simulation, BadParametersNameTheParameter) {
    auto message = [](SimulationSettings s) -> std::string {
        try {
            validate(s);
        } catch (const snowfx::plugin::InvalidArgument& e) {
            return e.what();
        }
        return "";
    };
    SimulationSettings s;
    s.pool = -5;
    EXPECT_EQ(message(s).rfind("pool:", 0), 0u) << message(s);
    s = {};
    s.time_step = 0;
    EXPECT_EQ(message(s).rfind("time_step:", 0), 0u) << message(s);
    s.time_step = -0.01;
    EXPECT_EQ(message(s).rfind("time_step:", 0), 0u) << message(s);
    s = {};
    s.wind.direction.x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(message(s).rfind("wind_direction:", 0), 0u) << message(s);
    s = {};
    s.wind.speed = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(message(s).rfind("wind_speed:", 0), 0u) << message(s);
    s = {};
    s.repose.angle_deg = 95;
    EXPECT_EQ(message(s).rfind("repose_angle:", 0), 0u) << message(s);
    EXPECT_EQ(message(SimulationSettings{}), "");
    // The simulation refuses to start with a bad parameter.
    s = {};
    s.pool = -1;
    EXPECT_THROW(Simulation(s, make_perlin_terrain(small_terrain(), 1), 1), snowfx::plugin::InvalidArgument);
}
