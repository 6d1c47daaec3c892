// Safe balls (media/safe_ball.h) skip the boundary queries of steps that
// cannot reach the boundary. They must leave every walk exactly as it was:
//   - the same random numbers give bit-identical walks (events, exit point,
//     direction, weight) with and without balls, over the general class:
//     half-space, slabs from optically thin to thick, spheres near and far
//     from the origin; albedos 0.9 to 0.99999, g from -0.3 to 0.89, sigma_t
//     1 and 3000 (snow), fast and exact modes, normal and diffuse incidence;
//   - walks with balls agree with the adding-doubling references within 3
//     standard errors: half-space reflectance and slab reflectance and
//     transmittance (optical thickness 0.5 to 32) for several (omega, g);
//   - and they do skip: deep in a half-space most queries are answered by a
//     ball (what makes them worth having).
#include "half_space_reference.h"
#include "walk_estimators.h"
#include "media/analytic_boundary.h"
#include "media/safe_ball.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

using namespace snowfx::media;
using namespace snowfx::media::testing;

namespace {

MediumCoefficients medium(double omega, double g, double sigma_t) {
    MediumCoefficients m = isotropic(omega, sigma_t);
    m.g = g;
    return m;
}

// Where walks start on each boundary, and the inward direction at normal incidence.
struct Shape {
    std::string label;
    std::unique_ptr<WalkBoundary> boundary;
    glm::dvec3 entry{0.0}, inward{0, -1, 0};
};

std::vector<Shape> shapes(double sigma_t) {
    std::vector<Shape> s;
    const double l = 1.0 / sigma_t;  // a mean free path
    s.push_back({"half-space", std::make_unique<HalfSpaceBoundary>()});
    for (double tau : {0.25, 2.0, 32.0}) s.push_back({"slab tau " + std::to_string(tau), std::make_unique<SlabBoundary>(tau * l)});
    for (double tau : {1.0, 40.0}) {
        const glm::dvec3 c(1e4, -3e3, 7e2);
        s.push_back({"sphere tau " + std::to_string(tau) + " far away", std::make_unique<SphereBoundary>(c, tau * l),
                     c + glm::dvec3(0, tau * l, 0)});
    }
    return s;
}

glm::dvec3 diffuse_inward(Rng& rng) {
    const double r = std::sqrt(rng.uniform()), phi = 6.283185307179586 * rng.uniform();
    return {r * std::cos(phi), -std::sqrt(std::max(0.0, 1.0 - r * r)), r * std::sin(phi)};
}

// R and T of walks entering a slab / half-space at the origin, normal incidence.
struct SlabEstimate {
    double r = 0, t = 0, r_se = 0, t_se = 0, lost = 0;
};

SlabEstimate estimate_slab(const MediumCoefficients& m, const WalkSettings& ws, const WalkBoundary& inner, int n,
                           uint64_t seed) {
    double sr = 0, sr2 = 0, st = 0, st2 = 0, lost = 0;
    for (int i = 0; i < n; ++i) {
        Rng rng(mix_seed(seed, uint64_t(i)));
        const SafeBallBoundary balls(inner, safe_ball_reach(m));
        const WalkResult w = random_walk(m, ws, glm::dvec3(0.0), glm::dvec3(0, -1, 0), balls, rng);
        const double x = w.weight.x;
        if (w.exited && w.normal.y > 0) sr += x, sr2 += x * x;
        if (w.exited && w.normal.y < 0) st += x, st2 += x * x;
        lost += w.capped_weight.x;
    }
    SlabEstimate e;
    e.r = sr / n, e.t = st / n, e.lost = lost / n;
    e.r_se = std::sqrt(std::max(0.0, sr2 / n - e.r * e.r) / n);
    e.t_se = std::sqrt(std::max(0.0, st2 / n - e.t * e.t) / n);
    return e;
}

}  // namespace

TEST(SafeBalls, LeaveEveryWalkBitIdentical) {
    int cases = 0;
    uint64_t skipped = 0, steps = 0;
    for (double sigma_t : {1.0, 3000.0})
        for (const Shape& s : shapes(sigma_t))
            for (double omega : {0.9, 0.999, 0.99999})
                for (double g : {-0.3, 0.0, 0.5, 0.89})
                    for (WalkMode mode : {WalkMode::Fast, WalkMode::Exact}) {
                        const MediumCoefficients m = medium(omega, g, sigma_t);
                        // A cap of 1024 keeps the exact mode's high-albedo walks affordable.
                        const WalkSettings ws = walk_settings(mode, 1024, g);
                        for (int i = 0; i < 40; ++i) {
                            const uint64_t seed = mix_seed(uint64_t(cases), uint64_t(i));
                            Rng dir_rng(seed ^ 0x1234);
                            const glm::dvec3 dir = i % 2 ? diffuse_inward(dir_rng) : s.inward;
                            Rng a(seed), b(seed);
                            const WalkResult plain = random_walk(m, ws, s.entry, dir, *s.boundary, a);
                            const SafeBallBoundary balls(*s.boundary, safe_ball_reach(m));
                            const WalkResult fast = random_walk(m, ws, s.entry, dir, balls, b);
                            const std::string what = s.label + " sigma_t " + std::to_string(sigma_t) + " omega " +
                                                     std::to_string(omega) + " g " + std::to_string(g) +
                                                     (mode == WalkMode::Fast ? " fast" : " exact") + " walk " +
                                                     std::to_string(i);
                            ASSERT_EQ(plain.exited, fast.exited) << what;
                            ASSERT_EQ(plain.capped, fast.capped) << what;
                            ASSERT_EQ(plain.bounces, fast.bounces) << what;
                            ASSERT_EQ(plain.length, fast.length) << what;
                            for (int c = 0; c < 3; ++c) {
                                ASSERT_EQ(plain.point[c], fast.point[c]) << what;
                                ASSERT_EQ(plain.direction[c], fast.direction[c]) << what;
                                ASSERT_EQ(plain.weight[c], fast.weight[c]) << what;
                                ASSERT_EQ(plain.capped_weight[c], fast.capped_weight[c]) << what;
                            }
                            skipped += balls.counts().skipped;
                            steps += balls.counts().skipped + balls.counts().ray_queries;
                        }
                        ++cases;
                    }
    // The comparison means something only if balls did answer many steps.
    EXPECT_GT(double(skipped), 0.3 * double(steps)) << skipped << " of " << steps;
    RecordProperty("skipped_fraction", std::to_string(double(skipped) / double(steps)));
}

TEST(SafeBalls, WalksMatchTheHalfSpaceReference) {
    HalfSpaceBoundary half;
    struct Case { double omega, g; };
    for (const Case k : {Case{0.9, 0.0}, Case{0.99, 0.5}, Case{0.999, 0.0}, Case{0.99, 0.89}}) {
        const double ref = half_space_reflectance(k.omega, k.g).normal;
        const MediumCoefficients m = medium(k.omega, k.g, 3000.0);
        const SlabEstimate e = estimate_slab(m, walk_settings(WalkMode::Exact, 4096, k.g), half, 60000,
                                             mix_seed(uint64_t(k.omega * 1e6), uint64_t(k.g * 100)));
        EXPECT_GE(ref, e.r - 3 * e.r_se) << "omega " << k.omega << " g " << k.g << ": " << e.r << " se " << e.r_se;
        EXPECT_LE(ref, e.r + e.lost + 3 * e.r_se) << "omega " << k.omega << " g " << k.g << ": " << e.r << " se " << e.r_se;
        EXPECT_LT(e.lost, e.r_se) << "the cap must not matter here";
    }
}

TEST(SafeBalls, WalksMatchTheSlabReference) {
    // Slabs of optical thickness 2^-1, 2^2 and 2^5 (sigma_t = 1: thickness in free paths).
    struct Case { double omega, g; int log2_tau; };
    for (const Case k : {Case{0.99, 0.5, -1}, Case{0.999, 0.0, 2}, Case{0.9, 0.89, 2}, Case{0.99, 0.89, 5},
                         Case{0.9999, 0.5, 5}}) {
        const double tau = std::ldexp(1.0, k.log2_tau);
        const half_space_detail::Fluxes ref = slab_fluxes(k.omega, k.g, k.log2_tau);
        const SlabBoundary slab(tau);
        const SlabEstimate e = estimate_slab(medium(k.omega, k.g, 1.0), walk_settings(WalkMode::Exact, 4096, k.g), slab,
                                             60000, mix_seed(uint64_t(k.log2_tau + 8), uint64_t(k.g * 100)));
        const std::string what = "omega " + std::to_string(k.omega) + " g " + std::to_string(k.g) + " tau " +
                                 std::to_string(tau);
        EXPECT_NEAR(e.r, ref.normal_r, 3 * e.r_se + e.lost) << what << " reflectance, se " << e.r_se;
        EXPECT_NEAR(e.t, ref.normal_t, 3 * e.t_se + e.lost) << what << " transmittance, se " << e.t_se;
        EXPECT_LT(e.lost, e.r_se) << what;
    }
}

TEST(SafeBalls, AnswerMostQueriesDeepInside) {
    // Snow-like: omega 0.9999, g 0.89, the fast mode; a 6 cm layer (sigma_t 3000: 180 free paths).
    const MediumCoefficients m = medium(0.9999, 0.89, 3000.0);
    const SlabBoundary slab(0.06);
    uint64_t skipped = 0, rays = 0, distances = 0;
    for (int i = 0; i < 2000; ++i) {
        Rng rng(mix_seed(77, uint64_t(i)));
        const SafeBallBoundary balls(slab, safe_ball_reach(m));
        random_walk(m, WalkSettings(), glm::dvec3(0.0), glm::dvec3(0, -1, 0), balls, rng);
        skipped += balls.counts().skipped, rays += balls.counts().ray_queries;
        distances += balls.counts().distance_queries;
    }
    const double steps = double(skipped + rays);
    EXPECT_LT(double(rays), 0.5 * steps) << "ray queries " << rays << " of " << steps << " steps";
    EXPECT_LT(double(rays + distances), 0.7 * steps) << "queries of both kinds " << rays + distances << " of " << steps;
    RecordProperty("ray_queries_per_step", std::to_string(double(rays) / steps));
    RecordProperty("distance_queries_per_step", std::to_string(double(distances) / steps));
}
