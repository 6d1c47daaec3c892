// Visibility in falling snow: the meteorological visibility the drawn flakes
// leave (Q_ext = 2, Koschmieder) against the measured relation between snow
// in the air and extinction, at every flake type and across the rates; and
// the clumps' cross-sections against the measured area ratio of aggregates.
// The physics and the sources: docs/snowfall.md, "Visibility".
#include "abi/generator.h"
#include "snowfx/common/constants.h"
#include "flakes/flake_cross_section.h"
#include "flakes/flake_population.h"
#include "snowfall/snowfall_generator.h"
#include "snowfall_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace snowfx::plugin;

namespace {

using snowfx::common::kPi;

// The generator with its default prototypes (what a user gets), over a
// small box: the visibility is computed from the model, not the box.
Output run_snowfall(const std::string& type, double rate) {
    test::SnowfallRun r;
    r.set_enum("flake_type", type);
    r.set("snowfall_rate", rate);
    r.set3("box_min", -300, 20, 40);
    r.set3("box_max", -299.5, 20.5, 40.5);
    r.time = 0.5;
    return r.run(11);
}

double stat(const Output& o, const std::string& name) {
    for (auto& s : o.stats)
        if (s.name == name) return s.value;
    throw std::runtime_error("missing stat " + name);
}

}  // namespace

// Stallabrass (1985), as used by Stoelinga and Warner (1999) for forecast
// visibility in snow: extinction β = 10.36·C^0.7776 per km for a snow mass
// concentration C in g/m³, so V = 3.912/β. Rasmussen et al. (1999) found the
// visibility at one snowfall rate to range over a factor of 3 to 10 (crystal
// type, riming, wetness); a flake model is within that scatter if its
// visibility lies within a factor √10 of the relation. Checked at the
// model's own water content for every flake type over the rates where it
// holds (docs/snowfall.md gives the whole table): aggregated snow (the
// default mix, dry and wet) from moderate to the heaviest, 1–10 mm/h;
// single crystals, which in nature fall in light snow, at 0.3–1 mm/h. Below
// 1 mm/h aggregates leave up to 1.3 times the band's top (the relation's
// exponent 0.78 against the constant area per mass of Holroyd's flakes);
// crystals-only snow of 3 mm/h and more, 1.1 times (flat plates seen edge-on).
TEST(SnowfallVisibility, FollowsTheMeasuredRelationWithinItsScatter) {
    const double band = std::sqrt(10.0);
    struct Case { const char* type; std::vector<double> rates; };
    const std::vector<Case> cases = {{"aggregates", {1.0, 3.0, 10.0}},
                                     {"mixed", {1.0, 3.0, 10.0}},
                                     {"wet", {1.0, 3.0, 10.0}},
                                     {"crystals", {0.3, 1.0}}};
    for (const Case& c0 : cases)
        for (double rate : c0.rates) {
            const char* type = c0.type;
            const Output o = run_snowfall(type, rate);
            const double c = stat(o, "water_content"), v = stat(o, "visibility");  // g/m³, m
            const double measured = 3.912 / (10.36 * std::pow(c, 0.7776)) * 1e3;
            std::printf("%-10s %5.1f mm/h  C %.3f g/m3  V %6.0f m  relation %6.0f m  ratio %.2f\n", type, rate, c, v,
                        measured, v / measured);
            EXPECT_LT(v / measured, band) << type << " at " << rate << " mm/h";
            EXPECT_GT(v / measured, 1 / band) << type << " at " << rate << " mm/h";
        }
}

// Heavier snow, shorter visibility, at every type; the extinction the image
// sees is half the meteorological one (diffraction stays within a pixel).
TEST(SnowfallVisibility, FallsWithTheRateAndCountsDiffractionOnce) {
    for (const char* type : {"aggregates", "mixed", "wet", "crystals"}) {
        double previous = 1e30;
        for (double rate : {0.1, 0.5, 2.0, 8.0}) {
            const Output o = run_snowfall(type, rate);
            const double v = stat(o, "visibility");
            EXPECT_LT(v, previous) << type << " at " << rate << " mm/h";
            previous = v;
            EXPECT_NEAR(v * 2 * stat(o, "extinction"), 3.912, 1e-9 * 3.912) << type;
        }
    }
}

// The default clumps show, averaged over directions, the measured share of
// the disc of their largest dimension (aggregates of a few mm: area ratio
// ~0.2–0.45, docs/snowfall.md), the largest dimension measured as a
// photograph does (the silhouette's span). The single crystals' faces fill
// 15–40 % of their disc, as the prototypes' dendrites do.
TEST(SnowfallVisibility, ClumpsShowTheMeasuredAreaRatio) {
    const Output o = run_snowfall("mixed", 1.0);
    ASSERT_EQ(o.media.size(), 1u);
    const std::vector<float>& discs = o.media[0].prototype_discs;
    double mean = 0;
    int clumps = 0;
    for (size_t k = 0; k < o.prototypes.size(); ++k) {
        const OutMesh& m = o.prototypes[k];
        const bool clump = m.name.rfind("aggregate_", 0) == 0;
        const double d = clump ? flakes::mean_projected_span(m.positions) : flakes::projected_span(m.positions, {0, 0, 1});
        // A clump's disc is twice its mean silhouette; a crystal's is its face.
        const double area = clump ? 0.5 * discs[4 * k] : discs[4 * k];
        const double ratio = area / (kPi / 4 * d * d);
        std::printf("%-12s D %.2f mm  area ratio %.3f\n", m.name.c_str(), d * 1e3, ratio);
        if (clump) {
            EXPECT_GT(ratio, 0.2) << m.name;
            EXPECT_LT(ratio, 0.45) << m.name;
            mean += ratio;
            ++clumps;
        } else {
            EXPECT_GT(ratio, 0.15) << m.name;
            EXPECT_LT(ratio, 0.4) << m.name;
        }
    }
    ASSERT_GT(clumps, 0);
    mean /= clumps;
    EXPECT_GT(mean, 0.25);
    EXPECT_LT(mean, 0.4);
}
