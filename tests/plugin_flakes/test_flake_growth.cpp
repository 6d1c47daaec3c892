// Reiter's automaton: the exact checks of docs/flakes.md, on
// the wedge implementation and on the full-grid oracle, and their agreement.
#include "plugin_flakes/flake_oracle.h"

#include "abi/generator.h"
#include "flakes/flake_growth.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <string>

using namespace snowfx::plugin::flakes;
using snowfx::test::FullGridFlake;

namespace {

GrowthParams params(double alpha, double beta, double gamma, int radius) {
    GrowthParams p;
    p.alpha = alpha; p.beta = beta; p.gamma = gamma; p.radius = radius;
    return p;
}

int64_t hex_ball(int64_t t) { return 3 * t * (t + 1) + 1; }

// Every cell compared bit for bit between the wedge and the oracle.
void expect_identical(const FlakeField& w, const FullGridFlake& o) {
    const int L = o.extent();
    int64_t mismatches = 0;
    for (int q = -L; q <= L; ++q)
        for (int r = -L; r <= L; ++r)
            if (w.s(q, r) != o.s(q, r)) {
                if (mismatches++ < 5) ADD_FAILURE() << "cell (" << q << "," << r << "): wedge " << w.s(q, r) << " oracle " << o.s(q, r);
            }
    EXPECT_EQ(mismatches, 0);
}

// The 12 images of every cell agree: masks exactly, values within 1e-9.
template <class Field>
void expect_d6_symmetric(const Field& f, int R) {
    int64_t mask_mismatch = 0;
    double max_ds = 0;
    const int L = int(std::ceil(2.0 * R / std::sqrt(3.0))) + 2;
    for (int q = -L; q <= L; ++q)
        for (int r = -L; r <= L; ++r) {
            Axial a{q, r};
            const double s0 = f.s(q, r);
            for (int refl = 0; refl < 2; ++refl) {
                Axial b = refl ? reflect30(a) : a;
                for (int k = 0; k < 6; ++k) {
                    const double s1 = f.s(b.q, b.r);
                    mask_mismatch += (s0 >= 1.0) != (s1 >= 1.0);
                    max_ds = std::max(max_ds, std::abs(s1 - s0));
                    b = rotate60(b);
                }
            }
        }
    EXPECT_EQ(mask_mismatch, 0);
    EXPECT_LT(max_ds, 1e-9);
}

}  // namespace

TEST(HexLattice, CanonicalCellIsInWedgeAndPreservesNorm) {
    for (int q = -30; q <= 30; ++q)
        for (int r = -30; r <= 30; ++r) {
            const Axial c = canonical_cell({q, r});
            EXPECT_TRUE(c.r >= 0 && c.r <= c.q) << q << "," << r;
            EXPECT_EQ(norm2(c.q, c.r), norm2(q, r));
            // All 12 images share the canonical cell.
            Axial b{q, r};
            for (int k = 0; k < 6; ++k) {
                const Axial cb = canonical_cell(b), cr = canonical_cell(reflect30(b));
                EXPECT_TRUE(cb.q == c.q && cb.r == c.r && cr.q == c.q && cr.r == c.r);
                b = rotate60(b);
            }
        }
}

// Exact check 1: β = 0, γ = 1 grows the hexagonal ball of radius t.
TEST(FlakeGrowth, PlateGrowsHexBallEveryStep) {
    for (double alpha : {1.0, 0.5, 2.0}) {
        const int R = 25;
        GrowthParams p = params(alpha, 0.0, 1.0, R);
        FlakeGrowth g(p);
        FullGridFlake o(p);
        for (int t = 1; t <= R; ++t) {
            const bool more = g.step();
            o.step();
            EXPECT_EQ(g.field().ice_cells(), hex_ball(t)) << "alpha " << alpha << " step " << t;
            EXPECT_EQ(o.ice_cells(), hex_ball(t)) << "alpha " << alpha << " step " << t;
            // The boundary is reached after exactly R steps.
            EXPECT_EQ(more, t < R) << "step " << t;
            EXPECT_EQ(o.touches_boundary(), t == R) << "step " << t;
        }
        EXPECT_TRUE(g.field().reached_boundary());
        EXPECT_EQ(g.field().steps(), R);
    }
}

// Exact check 2: β = 0, 0 < γ < 1: one ring every ⌈1/γ⌉ steps.
TEST(FlakeGrowth, SlowPlateOneRingPerCeilInverseGamma) {
    for (double gamma : {0.5, 0.25}) {
        const int period = int(std::ceil(1.0 / gamma));
        const int R = 12;
        FlakeGrowth g(params(1.0, 0.0, gamma, R));
        for (int t = 1; t <= R * period; ++t) {
            const bool more = g.step();
            EXPECT_EQ(g.field().ice_cells(), hex_ball(t / period)) << "gamma " << gamma << " step " << t;
            EXPECT_EQ(more, t < R * period) << "gamma " << gamma << " step " << t;
        }
        EXPECT_EQ(g.field().steps(), R * period);
    }
}

// Exact check 3: mass balance every step, on the oracle (which sees the whole
// disc) with the wedge equal to it bit for bit.
TEST(FlakeGrowth, MassBalanceEveryStep) {
    for (double beta : {0.4, 0.95}) {
        GrowthParams p = params(1.0, beta, 0.001, 20);
        p.noise = 0.01;
        p.gamma_jitter = 0.3;
        p.seed = 7;
        FullGridFlake o(p);
        double worst = 0;
        for (int t = 0; t < 200 && !o.touches_boundary(); ++t) {
            const double m0 = o.mass();
            const double predicted = o.predicted_mass_change();
            o.step();
            const double dm = o.mass() - m0;
            worst = std::max(worst, std::abs(dm - predicted) / m0);
        }
        EXPECT_LE(worst, 1e-7) << "beta " << beta;
    }
}

// Exact check 4: D6 symmetry (noise off on the oracle; noise on for the wedge,
// whose noise is keyed by the canonical cell).
TEST(FlakeGrowth, D6Symmetry) {
    GrowthParams p = params(1.0, 0.4, 0.001, 30);
    FullGridFlake o(p);
    o.run();
    expect_d6_symmetric(o, 30);
    p.noise = 0.02;
    p.gamma_jitter = 0.5;
    p.seed = 11;
    FlakeField w = grow_flake(p);
    expect_d6_symmetric(w, 30);
}

// Exact check 5: invariants during growth.
TEST(FlakeGrowth, Invariants) {
    const int R = 30;
    GrowthParams p = params(1.0, 0.4, 0.001, R);
    FullGridFlake o(p);
    for (int t = 0; t < 400 && !o.touches_boundary(); ++t) {
        o.step();
        if (t % 40 != 0) continue;
        for (int q = -o.extent(); q <= o.extent(); ++q)
            for (int r = -o.extent(); r <= o.extent(); ++r) {
                const double s = o.s(q, r);
                ASSERT_GE(s, 0.0);
                if (!o.interior(q, r)) {
                    ASSERT_EQ(s, p.beta) << "far field must stay at beta";
                }
                if (!o.ice(q, r)) continue;
                for (int k = 0; k < 6; ++k) {
                    const int nq = q + kNeighbourDq[k], nr = r + kNeighbourDr[k];
                    ASSERT_TRUE(o.ice(nq, nr) || o.receptive(nq, nr));
                }
            }
    }
}

TEST(FlakeGrowth, WedgeEqualsFullGridExactly) {
    struct Case { double alpha, beta, gamma, noise, jitter; };
    for (const Case& c : {Case{1.0, 0.4, 0.001, 0, 0}, Case{1.0, 0.95, 0.0, 0, 0}, Case{0.5, 0.35, 0.01, 0, 0},
                          Case{1.0, 0.4, 0.001, 0.02, 0.5}, Case{2.5, 0.6, 0.01, 0.01, 0.2}}) {
        GrowthParams p = params(c.alpha, c.beta, c.gamma, 24);
        p.noise = c.noise; p.gamma_jitter = c.jitter; p.seed = 3;
        p.max_steps = 3000;
        FullGridFlake o(p);
        const int steps = o.run();
        FlakeField w = grow_flake(p);
        EXPECT_EQ(w.steps(), steps) << "alpha " << c.alpha << " beta " << c.beta << " noise " << c.noise;
        expect_identical(w, o);
    }
}

// Large enough that the wedge update runs threaded; the result must not
// depend on it (compared with the oracle, which is single-threaded).
TEST(FlakeGrowth, ThreadedWedgeEqualsFullGrid) {
    GrowthParams p = params(1.0, 0.6, 0.01, 170);  // ~7.5k wedge cells: above the threading threshold
    p.noise = 0.005; p.seed = 5;
    p.max_steps = 60;
    FullGridFlake o(p);
    o.run();
    FlakeField w = grow_flake(p);
    expect_identical(w, o);
}

TEST(FlakeGrowth, BitIdenticalWhateverTheThreadCount) {
    GrowthParams p = params(1.0, 0.4, 0.001, 170);
    p.noise = 0.01; p.seed = 8; p.max_steps = 150;
    FlakeField many = grow_flake(p);
    FlakeField one = [&] {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        return grow_flake(p);
    }();
    for (int q = -200; q <= 200; ++q)
        for (int r = -200; r <= 200; ++r) ASSERT_EQ(many.s(q, r), one.s(q, r));
}

TEST(FlakeGrowth, FreezeStepRecordsWhenCellBecameIce) {
    FlakeField w = grow_flake(params(1.0, 0.0, 0.5, 10));
    for (int q = -10; q <= 10; ++q)
        for (int r = -10; r <= 10; ++r) {
            const int d = hex_distance(q, r);
            if (norm2(q, r) > 100) continue;
            const int expected = w.ice(q, r) ? 2 * d : -1;  // ring d freezes at step 2d
            EXPECT_EQ(w.freeze_step(q, r), expected) << q << "," << r;
        }
}

TEST(FlakeGrowth, RejectsUnstableAlphaAndWarnsAboveTwo) {
    GrowthParams p = params(2.7, 0.4, 0.001, 10);
    try {
        FlakeGrowth g(p);
        FAIL() << "alpha 2.7 accepted";
    } catch (const snowfx::plugin::InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos);
    }
    p.alpha = 2.5;
    std::string warning;
    FlakeGrowth g(p, [&](const std::string& w) { warning = w; });
    EXPECT_NE(warning.find("alpha"), std::string::npos);
    p.alpha = 1.0; p.beta = 1.0;
    EXPECT_THROW(FlakeGrowth{p}, snowfx::plugin::InvalidArgument);
}

TEST(FlakeGrowth, DeterministicBySeedAndNoiseDependsOnSeed) {
    GrowthParams p = params(1.0, 0.4, 0.001, 40);
    p.noise = 0.01; p.seed = 1;
    FlakeField a = grow_flake(p), b = grow_flake(p);
    p.seed = 2;
    FlakeField c = grow_flake(p);
    bool differs = false;
    for (int q = -40; q <= 40; ++q)
        for (int r = -40; r <= 40; ++r) {
            ASSERT_EQ(a.s(q, r), b.s(q, r));
            differs |= a.s(q, r) != c.s(q, r);
        }
    EXPECT_TRUE(differs);
}
