// Physical snowfall: sampled sizes follow Gunn and Marshall's exponential
// law by melted diameter (KS, every flake type and several rates), fall
// speeds Locatelli and Hobbs' power laws (KS of the scatter, regression
// slope), the water flux equals the rate, counts follow the number density,
// crystals fall flat and aggregates tumble uniformly, visibility inverts to
// the rate, aggregates are clumps of closed crystals.
#include "abi/generator.h"
#include "snowfx/common/constants.h"
#include "flakes/flake_aggregate.h"
#include "flakes/flake_cross_section.h"
#include "flakes/flake_population.h"
#include "snowfall/snowfall_generator.h"
#include "snowfall/snowfall_motion.h"
#include "snowfall/snowfall_physics.h"
#include "snowfall_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace snowfx::plugin;
using namespace snowfx::plugin::snowfall;

namespace {

using snowfx::common::kPi;

// Kolmogorov–Smirnov distance of a sample from a continuous CDF; at
// significance 0.001 the critical value is 1.949 / √n.
template <class Cdf>
double ks_distance(std::vector<double> x, Cdf cdf) {
    std::sort(x.begin(), x.end());
    const double n = double(x.size());
    double d = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        const double f = cdf(x[i]);
        d = std::max({d, f - i / n, (i + 1) / n - f});
    }
    return d;
}
double ks_critical(size_t n) { return 1.949 / std::sqrt(double(n)); }

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Motion settings in physical mode over a fake prototype layout (two
// crystals of 10 mm, four clumps of 4–10 mm): the particles are what is tested.
SnowfallSettings physical(FlakeMix mix, double rate) {
    PhysicsSettings ps;
    ps.rate = rate;
    ps.mix = mix;
    ps.crystal_melted_ratio = 0.15;
    SnowfallSettings s;
    s.physics = std::make_shared<SnowfallPhysics>(ps);
    s.prototype_count = 6;
    s.crystal_prototypes = 2;
    s.prototype_diameter = {0.01, 0.01, 0.004, 0.006, 0.008, 0.010};
    s.fall_speed_min = 0.1;
    s.fall_speed_max = 1e3;
    return s;
}

std::string kind_name(FlakeKind k) { return k == FlakeKind::Crystal ? "crystal" : k == FlakeKind::Aggregate ? "aggregate" : "wet"; }

}  // namespace

// By melted diameter each kind's flakes are exponential with Gunn and
// Marshall's slope (wet: slope / wet_growth), truncated at the size cut.
TEST(SnowfallPhysics, SizesFollowGunnMarshallForEveryTypeAndRate) {
    for (FlakeMix mix : {FlakeMix::Crystals, FlakeMix::Aggregates, FlakeMix::Mixed, FlakeMix::Wet})
        for (double rate : {0.3, 1.0, 5.0}) {
            const SnowfallSettings s = physical(mix, rate);
            const SnowfallMotion m(s);
            const SnowfallPhysics& ph = *s.physics;
            std::map<FlakeKind, std::vector<double>> melted;
            const int n = 20000;
            for (int i = 0; i < n; ++i) {
                const Particle p = m.particle(uint64_t(i));
                melted[p.kind].push_back(melted_diameter(p.kind, p.diameter * 1e3, 0.15));
            }
            for (auto& [kind, x] : melted) {
                const double L = ph.lambda(kind), a = ph.melted_min(kind), b = ph.melted_max(kind);
                const double norm = -std::expm1(-L * (b - a));
                const double d = ks_distance(x, [&](double v) { return -std::expm1(-L * (v - a)) / norm; });
                EXPECT_LT(d, ks_critical(x.size())) << kind_name(kind) << " at " << rate << " mm/h";
                const double expected_lambda = kind == FlakeKind::Wet ? gunn_marshall_lambda(rate) / 1.6
                                                                      : gunn_marshall_lambda(rate);
                EXPECT_DOUBLE_EQ(L, expected_lambda);
            }
            // Mixed: the crystals' share by number is their kind fraction (binomial, 4 s.d.).
            const double fc = ph.kind_fraction(FlakeKind::Crystal);
            const double nc = double(melted[FlakeKind::Crystal].size());
            EXPECT_NEAR(nc, fc * n, 4 * std::sqrt(n * fc * (1 - fc)) + 1e-9);
        }
}

// The slope 2.55 R^-0.48 mm⁻¹ and the intercept: N0 carries exactly the rate
// as water flux in the flakes up to the largest (max_diameter); for dry aggregates it lands within 5 % of Gunn and
// Marshall's own 3800 R^-0.87 at 1 mm/h (their flakes fell at ~1 m/s).
TEST(SnowfallPhysics, InterceptCarriesTheRateAsWaterFlux) {
    for (FlakeMix mix : {FlakeMix::Crystals, FlakeMix::Aggregates, FlakeMix::Mixed, FlakeMix::Wet})
        for (double rate : {0.2, 1.0, 4.0, 10.0}) {
            PhysicsSettings ps;
            ps.rate = rate;
            ps.mix = mix;
            const SnowfallPhysics ph(ps);
            // Flux = N0 Σ f_k ∫ e^{-Λx} (π/6) x³ v dx by the trapezoid rule on a log grid (not the code's Simpson).
            double flux = 0;
            for (int k = 0; k < 3; ++k) {
                const FlakeKind kind = FlakeKind(k);
                double share = mix == FlakeMix::Mixed ? (k == 0 ? 0.3 : k == 1 ? 0.7 : 0) : 0;
                if (mix == FlakeMix::Crystals) share = k == 0;
                if (mix == FlakeMix::Aggregates) share = k == 1;
                if (mix == FlakeMix::Wet) share = k == 2;
                if (share == 0) continue;
                const double L = ph.lambda(kind);
                double prev_x = 0, prev_f = 0, sum = 0;
                for (int i = 0; i <= 20000; ++i) {
                    const double x = 1e-4 * std::pow(ph.melted_max(kind) / 1e-4, i / 20000.0);
                    const double f = std::exp(-L * x) * kPi / 6 * x * x * x * fall_speed_law(kind, flake_diameter(kind, x, 0.15));
                    sum += 0.5 * (f + prev_f) * (x - prev_x);
                    prev_x = x;
                    prev_f = f;
                }
                flux += share * ph.n0() * sum;  // mm³ per m² per s
            }
            // 1 mm/h over 1 m² is 10⁶ mm³ per 3600 s.
            EXPECT_NEAR(flux * 3600 / 1e6 / rate, 1.0, 1e-4) << "flux of " << rate << " mm/h";
        }
    PhysicsSettings dry;
    dry.mix = FlakeMix::Aggregates;
    EXPECT_NEAR(SnowfallPhysics(dry).n0() / gunn_marshall_n0(1.0), 1.0, 0.05);
}

// The drawn flakes per m³: each kind's share of N0 integrated over its cut.
TEST(SnowfallPhysics, NumberDensityIsTheTruncatedIntegral) {
    for (double rate : {0.5, 2.0}) {
        PhysicsSettings ps;
        ps.rate = rate;
        const SnowfallPhysics ph(ps);  // mixed, 30 % crystals
        double n = 0;
        for (int k = 0; k < 2; ++k) {
            const FlakeKind kind = FlakeKind(k);
            const double L = ph.lambda(kind), a = melted_diameter(kind, 0.5, 0.15), b = melted_diameter(kind, 25, 0.15);
            n += (k == 0 ? 0.3 : 0.7) * ph.n0() * (std::exp(-L * a) - std::exp(-L * b)) / L;
        }
        EXPECT_NEAR(ph.number_density() / n, 1.0, 1e-9);
        // Real snowfall: ~10²–10³ aggregates per m³.
        EXPECT_GT(ph.number_density(), 100);
        EXPECT_LT(ph.number_density(), 1e4);
    }
}

// Each kind's speed is its law times a log-normal factor of mean 1 and
// log-s.d. speed_scatter (KS on ln v − ln law), and across sizes ln v rises
// with ln D at the law's exponent (least squares, within 4 standard errors).
TEST(SnowfallPhysics, FallSpeedsFollowLocatelliHobbs) {
    for (FlakeMix mix : {FlakeMix::Crystals, FlakeMix::Aggregates, FlakeMix::Wet}) {
        const SnowfallSettings s = physical(mix, 2.0);
        const SnowfallMotion m(s);
        const double sg = s.physics->settings().speed_scatter;
        std::vector<double> resid, lx, ly;
        for (int i = 0; i < 20000; ++i) {
            const Particle p = m.particle(uint64_t(i));
            const double d = p.diameter * 1e3;
            resid.push_back(std::log(p.fall_speed / fall_speed_law(p.kind, d)));
            lx.push_back(std::log(d));
            ly.push_back(std::log(p.fall_speed));
            ASSERT_GE(p.fall_speed, 0.5 * fall_speed_law(p.kind, d) - 1e-12);
            ASSERT_LE(p.fall_speed, 2.0 * fall_speed_law(p.kind, d) + 1e-12);
        }
        const double dks = ks_distance(resid, [&](double r) { return normal_cdf((r + 0.5 * sg * sg) / sg); });
        EXPECT_LT(dks, ks_critical(resid.size())) << int(mix);
        double mx = 0, my = 0;
        for (size_t i = 0; i < lx.size(); ++i) { mx += lx[i]; my += ly[i]; }
        mx /= double(lx.size());
        my /= double(ly.size());
        double sxx = 0, sxy = 0;
        for (size_t i = 0; i < lx.size(); ++i) { sxx += (lx[i] - mx) * (lx[i] - mx); sxy += (lx[i] - mx) * (ly[i] - my); }
        const double slope = sxy / sxx, se = sg / std::sqrt(sxx);
        const double expected = mix == FlakeMix::Crystals ? 0.0 : mix == FlakeMix::Aggregates ? 0.16 : 0.27;
        EXPECT_NEAR(slope, expected, 4 * se) << int(mix);
    }
    // Locatelli and Hobbs' numbers themselves: 5 mm dry aggregates ~1.03 m/s, 10 mm wet ~1.48 m/s.
    EXPECT_NEAR(fall_speed_law(FlakeKind::Aggregate, 5.0), 0.8 * std::pow(5.0, 0.16), 1e-12);
    EXPECT_NEAR(fall_speed_law(FlakeKind::Wet, 10.0), 0.79 * std::pow(10.0, 0.27), 1e-12);
    EXPECT_NEAR(fall_speed_law(FlakeKind::Crystal, 3.0), 0.3, 1e-12);
}

// Crystals fall flat: their normal (prototype z) stays within `tilt` of the
// vertical; aggregates' orientations are uniform (cos of the z axis to +Y
// uniform in [−1, 1], KS), at any time.
TEST(SnowfallPhysics, CrystalsFallFlatAndAggregatesTumbleUniformly) {
    SnowfallSettings s = physical(FlakeMix::Mixed, 1.0);
    s.tilt = 15;
    const SnowfallMotion m(s);
    std::vector<double> cos_agg;
    int crystals = 0;
    for (int i = 0; i < 20000; ++i) {
        const Particle p = m.particle(uint64_t(i));
        const glm::dvec3 z = m.state(p, 7.3).rotation * glm::dvec3(0, 0, 1);
        if (p.kind == FlakeKind::Crystal) {
            ASSERT_GE(z.y, std::cos(15 * kPi / 180) - 1e-9);
            ASSERT_LT(p.prototype, 2u);
            ++crystals;
        } else {
            cos_agg.push_back(z.y);
            ASSERT_GE(p.prototype, 2u);
        }
        EXPECT_NEAR(p.scale * s.prototype_diameter[p.prototype], p.diameter, 1e-12);
    }
    EXPECT_GT(crystals, 0);
    EXPECT_LT(ks_distance(cos_agg, [](double c) { return 0.5 * (c + 1); }), ks_critical(cos_agg.size()));
}

namespace {

// The generator's runs at t = 1 s; seed 4 unless a test says otherwise.
struct SnowfallRun : test::SnowfallRun {
    SnowfallRun() { time = 1.0; }
    Output run(uint64_t seed = 4) { return test::SnowfallRun::run(seed); }
};

// Small prototypes: cheap to grow; a 1 m³ box far from the origin unless given.
SnowfallRun small(bool box = true) {
    SnowfallRun r;
    r.set("radius", 16);
    r.set("triangle_budget", 300);
    r.set("flake_count", 3);
    r.set("aggregate_count", 3);
    r.set("aggregate_crystals", 6);
    if (box) {
        r.set3("box_min", 10, 0, -20);
        r.set3("box_max", 11, 1, -19);
    }
    return r;
}

double stat(const Output& o, const std::string& name) {
    for (auto& s : o.stats)
        if (s.name == name) return s.value;
    throw std::runtime_error("missing stat " + name);
}

}  // namespace

// The generator: count = density × volume, one medium record that says so,
// prototypes crystals then clumps with a disc each, and the same output for
// the same seed and time.
TEST(SnowfallPhysics, GeneratorCountsFollowTheDensityAndDescribeTheMedium) {
    for (const char* type : {"crystals", "aggregates", "mixed", "wet"}) {
        SnowfallRun r = small(false);
        r.set_enum("flake_type", type);
        r.set("snowfall_rate", 2.0);
        r.set3("box_min", 10, 0, -20);
        r.set3("box_max", 12, 1.5, -19);  // 3 m³
        const Output o = r.run();
        const double n = stat(o, "number_density");
        ASSERT_EQ(o.instances.size(), 1u);
        EXPECT_EQ(double(o.instances[0].prototype_ids.size()), std::round(n * 3.0)) << type;
        ASSERT_EQ(o.media.size(), 1u);
        EXPECT_NEAR(o.media[0].number_density, std::round(n * 3.0) / 3.0, 1e-9);
        EXPECT_EQ(o.media[0].prototype_discs.size(), 4 * o.prototypes.size());
        for (size_t k = 0; k < o.prototypes.size(); ++k) EXPECT_GT(o.media[0].prototype_discs[4 * k], 0.0f);
        const size_t clumps = std::string(type) == "crystals" ? 0 : 3;
        EXPECT_EQ(o.prototypes.size(), 3 + clumps) << type;
        const Output again = r.run();
        EXPECT_EQ(again.instances[0].transforms, o.instances[0].transforms);
        EXPECT_EQ(again.instances[0].prototype_ids, o.instances[0].prototype_ids);
    }
}

// A visibility asks for the rate that leaves it: the visibility the
// generator reports for a rate (its own measure of the drawn flakes) asks
// back for that rate within 1 %; heavier snow, less visibility.
TEST(SnowfallPhysics, VisibilityInvertsToTheRate) {
    double previous = 1e30;
    for (double rate : {0.3, 1.5, 6.0}) {
        SnowfallRun by_rate = small();
        by_rate.set("snowfall_rate", rate);
        const double v = stat(by_rate.run(), "visibility");
        EXPECT_LT(v, previous) << rate << " mm/h";
        previous = v;
        SnowfallRun by_visibility = small();
        by_visibility.set("visibility", v);
        const Output o = by_visibility.run();
        EXPECT_NEAR(stat(o, "snowfall_rate") / rate, 1.0, 0.01) << v << " m";
        EXPECT_NEAR(stat(o, "visibility") / v, 1.0, 0.01) << v << " m";
    }
    SnowfallRun clear = small();
    clear.set("visibility", 1e6);
    EXPECT_THROW(clear.run(), InvalidArgument);
}

// Aggregates are clumps: as many closed crystals as asked (each crystal's
// volume positive), their largest dimension grows with the count, and the
// population's clumps come in increasing size.
TEST(SnowfallPhysics, AggregatesAreClumpsOfClosedCrystals) {
    flakes::PopulationSettings ps;
    ps.crystals.growth.radius = 16;
    ps.crystals.count = 2;
    ps.crystals.mesh.triangle_budget = 300;
    ps.crystals.mesh.diameter = 0.003;
    ps.aggregates = 4;
    ps.max_crystals = 12;
    const auto pop = flakes::flake_population(ps, nullptr);
    ASSERT_EQ(pop->meshes.size(), 6u);
    const double crystal_volume = pop->ice_volume[0];
    ASSERT_GT(crystal_volume, 0);
    for (int k = 2; k < 6; ++k) {
        const int n_crystals = int(std::lround(3 * std::pow(4.0, (k - 2) / 3.0)));
        // Each crystal scaled to 2.5 mm: volume × (2.5/3)³, summed.
        const double expected = n_crystals * 0.5 * (pop->ice_volume[0] + pop->ice_volume[1]) * std::pow(2.5 / 3.0, 3);
        EXPECT_NEAR(pop->ice_volume[size_t(k)] / expected, 1.0, 0.15) << "clump " << k;  // the two crystals differ a little
        EXPECT_GT(pop->diameter[size_t(k)], 2.5e-3);
    }
    // Twelve crystals reach farther than three.
    EXPECT_GT(pop->diameter[5], 1.2 * pop->diameter[2]);
    // Melted diameter ratio of the crystals: (0.917·6V/(πD³))^⅓.
    const double v = 0.5 * (pop->ice_volume[0] + pop->ice_volume[1]);
    EXPECT_NEAR(pop->crystal_melted_ratio, std::cbrt(0.917 * 6 * v / (kPi * std::pow(0.003, 3))), 0.01 * pop->crystal_melted_ratio);
    // A crystal's disc is its face: area between 10 % and 100 % of the hexagon through its tips.
    const double hexagon = 3 * std::sqrt(3.0) / 2 * 0.0015 * 0.0015;
    EXPECT_GT(pop->discs[0], 0.1 * hexagon);
    EXPECT_LT(pop->discs[0], 1.0 * hexagon);
}

// The silhouette of a unit cube seen along an axis is 1 and along a diagonal
// √3; its mean over directions is a quarter of its surface (Cauchy): 1.5.
TEST(SnowfallPhysics, SilhouettesOfAKnownSolid) {
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::vector<uint32_t> idx = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
    EXPECT_NEAR(flakes::enclosed_volume(p, idx), 1.0, 1e-12);
    EXPECT_NEAR(flakes::silhouette_area(p, idx, {0, 0, 1}, 512), 1.0, 0.01);
    EXPECT_NEAR(flakes::silhouette_area(p, idx, {1, 1, 1}, 512), std::sqrt(3.0), 0.01);
    EXPECT_NEAR(flakes::mean_silhouette_area(p, idx, 256, 256), 1.5, 0.015);
    EXPECT_NEAR(flakes::projected_face_area(p, idx, {0, 0, 1}), 1.0, 1e-12);
}
