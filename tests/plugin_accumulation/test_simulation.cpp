// The whole simulation: mass bookkeeping, determinism, one frame alone,
// thread-count independence and parameter validation.
#include "accumulation/simulation.h"
#include "accumulation/terrain.h"
#include "abi/generator.h"
#include "helpers.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::plugin::accumulation::test;
using Shape = EmitterSettings::Shape;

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
    s.drift_every = 2;
    return s;
}

// Flat ground 3 m wide with a raised table: a 1 m square block 0.8 m high
// (its side is an obstacle, not snow; the snow it sheds stays below its top).
constexpr double kTableHalf = 0.5, kTableHeight = 0.8;
Heightfield table_ground(double dx) {
    const int n = int(std::lround(3.0 / dx)) + 1;
    return field_of(n, dx, -1.5, -1.5, [](double x, double z) {
        return std::fabs(x) <= kTableHalf && std::fabs(z) <= kTableHalf ? kTableHeight : 0.0;
    });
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
    for (int mode = 0; mode < 3; ++mode) {
        const bool stab = mode > 0;
        SimulationSettings s = small_settings();
        s.stabilisation = stab;
        s.wind.enabled = stab;  // with stabilisation, exercise the wind drift too
        s.repose.open_border = mode == 2;
        if (mode == 2) s.accumulation_rate = 0.2;  // deeper than a border node holds
        Simulation sim(s, make_perlin_terrain(small_terrain(), 3), 3);
        sim.advance_to(120);
        ASSERT_GT(sim.totals().deposits, 1000) << "too few deposits to test anything";
        const double deposited = sim.quanta_volume(sim.totals().deposited_quanta);
        const double outflow = sim.quanta_volume(sim.totals().outflow_quanta);
        EXPECT_NEAR(sim.field().snow_volume() + outflow, deposited, 1e-6 * deposited) << "mode " << mode;
        EXPECT_EQ(sim.field().total_snow() + sim.totals().outflow_quanta, sim.totals().deposited_quanta);
        if (mode == 2) {
            EXPECT_GT(sim.totals().outflow_quanta, 0) << "nothing slid over the open border";
        } else {
            EXPECT_EQ(sim.totals().outflow_quanta, 0);
        }
        // Every particle born has landed, left the grid, expired or is in the air.
        int64_t alive = 0;
        for (uint8_t a : sim.particles().pool().alive) alive += a;
        const SimulationTotals& t = sim.totals();
        EXPECT_EQ(t.births, t.deposits + t.lost + t.expired + alive);
        // Further stabilisation passes move snow and keep the volume.
        const int64_t before = sim.field().total_snow() + sim.totals().outflow_quanta;
        const auto snow_before = sim.field().snow();
        for (int k = 0; k < 20; ++k) sim.stabilise();
        EXPECT_EQ(sim.field().total_snow() + sim.totals().outflow_quanta, before);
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
    // Sky snowfall with wind on hills, and a disc pour onto a table.
    for (int scene = 0; scene < 2; ++scene) {
        SimulationSettings s = small_settings();
        s.pool = 20000;
        s.wind.enabled = scene == 0;
        if (scene == 1) {
            s.emitter.shape = Shape::disc;
            s.emitter.position = {0.3, 1.2, 0.1};
            s.emitter.radius = 0.3;
            s.emitter.rate = 0.05;
        }
        auto run = [&](int threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
            Simulation sim(s, scene == 0 ? make_perlin_terrain(small_terrain(), 5) : table_ground(0.05), 5);
            sim.advance_to(96);
            return sim;
        };
        const Simulation one = run(1);
        const Simulation two = run(2);
        ASSERT_GT(one.totals().deposits, 1000);
        expect_same(one, two);
    }
}

TEST(Simulation, FrameComputedAloneEqualsFrameOfAFullRun) {
    // Frame by frame, step by step or at once (each call returns settled; the
    // next step must see the same lagged surface), without and with wind (a
    // drift pass then falls on every frame boundary).
    for (bool wind : {false, true}) {
        SimulationSettings s = small_settings();
        s.wind.enabled = wind;
        Simulation full(s, make_perlin_terrain(small_terrain(), 2), 2);
        for (int frame = 1; frame <= 10; ++frame) full.advance_to(full.steps_for_frame(frame, 24.0));
        Simulation steps(s, make_perlin_terrain(small_terrain(), 2), 2);
        while (steps.steps_done() < full.steps_done()) steps.step();
        Simulation alone(s, make_perlin_terrain(small_terrain(), 2), 2);
        alone.advance_to(alone.steps_for_frame(10, 24.0));
        ASSERT_GT(alone.totals().deposits, 100) << "wind " << wind;
        expect_same(full, alone);
        expect_same(steps, alone);
    }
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
    s = {};
    s.emitter.rate = -1;
    EXPECT_EQ(message(s).rfind("emitter_rate:", 0), 0u) << message(s);
    s = {};
    s.emitter.shape = Shape::mesh;
    EXPECT_EQ(message(s).rfind("emitter_mesh:", 0), 0u) << message(s);
    s = {};
    s.emitter.radius = std::numeric_limits<double>::infinity();
    EXPECT_EQ(message(s).rfind("emitter_radius:", 0), 0u) << message(s);
    // An emitter below the ground under it.
    s = {};
    s.emitter.shape = Shape::point;
    s.emitter.position = {0, -5, 0};
    try {
        Simulation sim(s, make_perlin_terrain(small_terrain(), 1), 1);
        ADD_FAILURE() << "expected an error";
    } catch (const snowfx::plugin::InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("emitter_position:", 0), 0u) << e.what();
    }
    EXPECT_EQ(message(SimulationSettings{}), "");
    // The simulation refuses to start with a bad parameter.
    s = {};
    s.pool = -1;
    EXPECT_THROW(Simulation(s, make_perlin_terrain(small_terrain(), 1), 1), snowfx::plugin::InvalidArgument);
}

// The repose rule at every step (every rendered frame and between them),
// during snowfall, whatever the rate: sky snowfall with wind on hills, and
// sky snowfall onto a raised table (the excess slides off its rim).
TEST(Simulation, NoSlopeIsSteeperThanTheAngleAtAnyStepForAnyRate) {
    for (double rate : {0.02, 0.2, 1.0}) {
        for (int scene = 0; scene < 2; ++scene) {
            SimulationSettings s = small_settings();
            s.accumulation_rate = rate;
            s.wind.enabled = scene == 0;
            s.spawn_height = 1.5;  // above the deepest snow
            Simulation sim(s, scene == 0 ? make_perlin_terrain(small_terrain(), 7) : table_ground(0.05), 7);
            const double limit = std::tan((s.repose.angle_deg + 1.0) * snowfx::common::kPi / 180.0);
            double worst = 0;
            for (int k = 0; k < 48; ++k) {
                sim.step();
                worst = std::max(worst, max_snow_slope(sim.field()));
            }
            ASSERT_GT(sim.field().snow_volume(), 0.3 * rate * 9.0) << "too little snow to test anything";
            EXPECT_LE(worst, limit) << "rate " << rate << " scene " << scene << ": "
                                    << deg(std::atan(worst)) << " deg";
        }
    }
}

// Snow falling from the sky onto a raised table: the top's snow rises from
// the rim at the repose angle; no slope anywhere is ever steeper.
TEST(Simulation, SnowOntoARaisedTableSpillsOverItsRimAtTheReposeAngle) {
    struct Case { double rate, angle; };
    for (const Case c : {Case{0.05, 40}, Case{0.3, 40}, Case{0.3, 50}, Case{1.0, 40}}) {
        SimulationSettings s;
        s.pool = 60000;
        s.spawn_height = 1.0;  // above the deepest snow
        s.accumulation_rate = c.rate;
        s.repose.angle_deg = c.angle;
        Simulation sim(s, table_ground(0.02), 4);
        const double depth = 0.25;  // flat depth to reach (about; the sky starts full)
        const uint64_t steps = uint64_t(depth / c.rate / sim.dt());
        const double limit = std::tan((c.angle + 1.0) * snowfx::common::kPi / 180.0);
        double worst = 0;
        for (uint64_t k = 0; k < steps; ++k) {
            sim.step();
            worst = std::max(worst, max_snow_slope(sim.field()));
        }
        const Heightfield& f = sim.field();
        const double centre = f.depth(f.index(f.nx() / 2, f.nz() / 2));
        ASSERT_GT(centre, 0.15) << "too little snow on the table";
        EXPECT_NEAR(rim_flank_deg(f, -kTableHalf, kTableHalf, -kTableHalf, kTableHalf, kTableHeight), c.angle, 2.0)
            << "rate " << c.rate;
        EXPECT_LE(worst, limit) << "rate " << c.rate << ": " << deg(std::atan(worst)) << " deg";
    }
}

// Snow poured from a point onto flat ground builds a cone at the repose
// angle, at any rate; no slope is ever steeper on the way.
TEST(Simulation, PouredPilesStandAtTheReposeAngleAtAnyRate) {
    struct Case { double rate, angle; Shape shape; };
    for (const Case c : {Case{0.004, 40, Shape::point}, Case{0.02, 30, Shape::point}, Case{0.02, 40, Shape::disc},
                         Case{0.02, 50, Shape::point}, Case{0.1, 40, Shape::point}}) {
        SimulationSettings s;
        s.pool = 3000;
        s.emitter.shape = c.shape;
        s.emitter.position = {0.1, 1.0, -0.05};
        s.emitter.radius = 0.05;
        s.emitter.rate = c.rate;
        s.repose.angle_deg = c.angle;
        Simulation sim(s, field_of(151, 0.02, -1.5, -1.5, [](double, double) { return 0.0; }), 9);
        const double volume = 0.12;
        const uint64_t steps = uint64_t(volume / c.rate / sim.dt()) + 48;
        const double limit = std::tan((c.angle + 1.0) * snowfx::common::kPi / 180.0);
        double worst = 0;
        for (uint64_t k = 0; k < steps; ++k) {
            sim.step();
            worst = std::max(worst, max_snow_slope(sim.field()));
        }
        // The pour delivers its rate as the pile grows towards it: the
        // snow down equals rate x time, but for the snow in the air (at
        // most one fall, 1 s, which shortens as the pile rises).
        const double t = double(steps) * sim.dt();
        EXPECT_NEAR(sim.field().snow_volume(), c.rate * t, c.rate * 0.6 + 0.03 * c.rate * t) << "rate " << c.rate;
        EXPECT_NEAR(pile_flank_deg(sim.field()), c.angle, 2.0) << "rate " << c.rate << " angle " << c.angle;
        EXPECT_LE(worst, limit) << "rate " << c.rate << ": " << deg(std::atan(worst)) << " deg";
    }
}

// The same pour and the same table 1e4 m from the origin and 1 km up: the
// simulation's positions, cells and slopes must not depend on where the
// grid lies (a float position there is ~1 mm coarse, a cell 20 mm).
TEST(Simulation, PilesFarFromTheOriginStandAtTheReposeAngle) {
    const glm::dvec3 o(1e4, 1e3, -2.5e3);
    {
        SimulationSettings s;
        s.pool = 3000;
        s.emitter.shape = Shape::point;
        s.emitter.position = o + glm::dvec3(0.1, 1.0, -0.05);
        s.emitter.rate = 0.02;
        s.repose.angle_deg = 40;
        Simulation sim(s, field_of(151, 0.02, o.x - 1.5, o.z - 1.5, [&](double, double) { return o.y; }), 9);
        const uint64_t steps = uint64_t(0.12 / s.emitter.rate / sim.dt()) + 48;
        double worst = 0;
        for (uint64_t k = 0; k < steps; ++k) {
            sim.step();
            worst = std::max(worst, max_snow_slope(sim.field()));
        }
        const double t = double(steps) * sim.dt();
        EXPECT_NEAR(sim.field().snow_volume(), s.emitter.rate * t, s.emitter.rate * 0.6 + 0.03 * s.emitter.rate * t);
        EXPECT_NEAR(pile_flank_deg(sim.field()), 40.0, 2.0) << "poured pile far from the origin";
        EXPECT_LE(worst, std::tan(41.0 * snowfx::common::kPi / 180.0)) << deg(std::atan(worst)) << " deg";
    }
    {
        SimulationSettings s;
        s.pool = 60000;
        s.spawn_height = 1.0;
        s.accumulation_rate = 0.3;
        s.repose.angle_deg = 40;
        const double dx = 0.02;
        const int n = int(std::lround(3.0 / dx)) + 1;
        Simulation sim(s, field_of(n, dx, o.x - 1.5, o.z - 1.5, [&](double x, double z) {
                           return std::fabs(x - o.x) <= kTableHalf && std::fabs(z - o.z) <= kTableHalf ? o.y + kTableHeight : o.y;
                       }), 4);
        const uint64_t steps = uint64_t(0.25 / s.accumulation_rate / sim.dt());
        double worst = 0;
        for (uint64_t k = 0; k < steps; ++k) {
            sim.step();
            worst = std::max(worst, max_snow_slope(sim.field()));
        }
        const Heightfield& f = sim.field();
        ASSERT_GT(f.depth(f.index(f.nx() / 2, f.nz() / 2)), 0.15) << "too little snow on the table";
        EXPECT_NEAR(rim_flank_deg(f, o.x - kTableHalf, o.x + kTableHalf, o.z - kTableHalf, o.z + kTableHalf,
                                  o.y + kTableHeight), 40.0, 2.0) << "table far from the origin";
        EXPECT_LE(worst, std::tan(41.0 * snowfx::common::kPi / 180.0)) << deg(std::atan(worst)) << " deg";
    }
}
