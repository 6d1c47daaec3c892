// Particle motion: terminal speed, no tunnelling, lifespan, wind drift.
#include "accumulation/particles.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace snowfx::plugin::accumulation;
using namespace snowfx::plugin::accumulation::test;

namespace {

ParticleSettings one_particle(double vt) {
    ParticleSettings p;
    p.pool = 1;
    p.terminal_speed = vt;
    p.flurry = 0;
    p.quanta_per_second = 1e6;
    p.lifespan = 1e6;
    p.emitter = Emitter::box({0, 50, 0}, {0, 50, 0});
    p.prewarm_y0 = 50.0;
    return p;
}

void place(ParticleSystem& ps, glm::vec3 p, glm::vec3 v) {
    ps.pool().pos[0] = p;
    ps.pool().vel[0] = v;
    ps.pool().alive[0] = 1;
    ps.pool().age[0] = 0;
    ps.pool().life[0] = 1e6f;
}

}  // namespace

TEST(Particles, StillAirGivesTheTerminalSpeed) {
    for (double vt : {0.3, 1.0, 1.5}) {
        Heightfield f = flat_field(8, 1.0, -1000.0);
        ParticleSystem ps(one_particle(vt), 1);
        const WindField calm(WindSettings{}, 1);
        place(ps, {0, 0, 0}, {0, 0, 0});
        for (uint64_t s = 1; s <= 100; ++s) ps.step(s, 0.02, calm, f);
        EXPECT_NEAR(ps.pool().vel[0].y, -vt, 1e-4 * vt);
    }
}

TEST(Particles, TenTimesTerminalSpeedDoesNotPassThroughTheSurface) {
    const double vt = 1.0, dx = 0.02;
    // Straight down at 10x terminal speed with a long step (0.5 m per step).
    {
        Heightfield f = flat_field(64, dx, 0.0);
        ParticleSystem ps(one_particle(vt), 1);
        const WindField calm(WindSettings{}, 1);
        place(ps, {0.01f, 0.3f, 0.01f}, {0, -10.0f * float(vt), 0});
        ps.step(1, 0.05, calm, f);
        ASSERT_EQ(ps.pool().alive[0], 0) << "the particle neither landed nor is above ground";
        EXPECT_GT(f.total_snow(), 0) << "no deposit";
        EXPECT_NEAR(ps.pool().pos[0].y, 0.0f, 2e-3f);
    }
    // Sideways at 10x terminal speed towards a wall one node thick and 0.2 m
    // high: without substeps one step would jump right over it.
    {
        Heightfield f = flat_field(64, dx, 0.0);
        const int wall_i = 40;
        for (int j = 0; j < f.nz(); ++j) f.ground()[f.index(wall_i, j)] = 0.2f;
        f.refresh_top();
        const float wall_x = float(f.x0() + wall_i * dx);
        ParticleSystem ps(one_particle(vt), 1);
        const WindField calm(WindSettings{}, 1);
        place(ps, {wall_x - 0.15f, 0.1f, 0.0f}, {10.0f * float(vt), 0, 0});
        ps.step(1, 0.04, calm, f);
        ASSERT_EQ(ps.pool().alive[0], 0) << "passed through the wall";
        EXPECT_LE(ps.pool().pos[0].x, wall_x + 1e-4f);
        EXPECT_GE(ps.pool().pos[0].x, wall_x - float(dx));
    }
}

TEST(Particles, ExpireAtTheEndOfTheirLifespan) {
    Heightfield f = flat_field(8, 1.0, -1000.0);
    ParticleSettings p = one_particle(1.0);
    p.pool = 200;
    p.lifespan = 1.0;
    ParticleSystem ps(p, 7);
    const WindField calm(WindSettings{}, 1);
    int64_t expired = 0;
    for (uint64_t s = 0; s < 60; ++s) expired += ps.step(s, 0.05, calm, f).expired;  // 3 s
    // Lifespans are drawn in [0.5, 1] s and a dead particle is reborn at the
    // next step (0.05 s): in 3 s each particle ends between 2 and 5 lives.
    EXPECT_GE(expired, 2 * 200);
    EXPECT_LE(expired, 5 * 200);
}

TEST(Particles, WindCarriesFlakesDownwind) {
    // Flakes follow the air: over a fall of T seconds the mean drift is
    // wind_speed * T (minus the short drag transient), with flurry spread.
    Heightfield f = flat_field(201, 0.5, 0.0);  // 100 m wide
    ParticleSettings p = one_particle(1.0);
    p.pool = 2000;
    p.flurry = 0.2;
    p.emitter = Emitter::box({-1, 5, -1}, {1, 5, 1});
    // Every flake, including those born at step 0, starts over [-1, 1]^2 at
    // 5 m (the prewarm starts at the emitter's height: no fall so far).
    p.prewarm_y0 = 5.0;
    ParticleSystem ps(p, 3);
    WindSettings w;
    w.enabled = true;
    w.speed = 2.0;
    w.gust = 0;
    const WindField wind(w, 3);
    double sum_x = 0, sum_z = 0, sum_xx = 0;
    int64_t n = 0;
    for (uint64_t s = 0; s < 400 && n < 2000; ++s) {
        ps.step(s, 0.02, wind, f);
        for (size_t i = 0; i < ps.pool().size(); ++i)
            if (ps.pool().hit[i]) {
                const double x = ps.pool().hit_xz[i].x;
                sum_x += x; sum_xx += x * x; sum_z += ps.pool().hit_xz[i].y; ++n;
            }
    }
    ASSERT_GE(n, 1000);
    const double mean_x = sum_x / n, sd = std::sqrt(sum_xx / n - mean_x * mean_x);
    // 5 m at 1 m/s = 5 s, wind speed 2 m/s; velocity starts at (wind, -vt).
    EXPECT_NEAR(mean_x, 10.0, 4 * sd / std::sqrt(double(n)) + 0.05);
    EXPECT_NEAR(sum_z / n, 0.0, 4 * sd / std::sqrt(double(n)) + 0.05);
}

TEST(Particles, FlakesBelowTheBorderSurfaceDoNotBlowInAndPileAtTheBorder) {
    // Ground at 0.5 m; a flake just outside the grid at 0.2 m (it would have
    // landed beyond the grid) blown inwards must be lost, not deposited.
    Heightfield f = flat_field(32, 0.05, 0.5);
    ParticleSystem ps(one_particle(1.0), 1);
    const WindField calm(WindSettings{}, 1);
    place(ps, {float(f.x1()) + 0.02f, 0.2f, 0.0f}, {-5.0f, 0.0f, 0.0f});
    const StepCounters c = ps.step(1, 0.05, calm, f);
    EXPECT_EQ(c.lost, 1);
    EXPECT_EQ(c.deposits, 0);
    EXPECT_EQ(f.total_snow(), 0);
    // The same flake above the surface blows in and flies on.
    place(ps, {float(f.x1()) + 0.02f, 0.9f, 0.0f}, {-5.0f, 0.0f, 0.0f});
    const StepCounters d = ps.step(2, 0.05, calm, f);
    EXPECT_EQ(d.lost + d.deposits, 0);
    EXPECT_EQ(ps.pool().alive[0], 1);
}
