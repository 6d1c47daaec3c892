// Snow optics formulas against docs/snow-optics.md, and parameter validation.
#include "media/snow_optics.h"

#include <gtest/gtest.h>
#include <stdexcept>

using namespace snowfx::media;

TEST(SnowOptics, IceAbsorptionMatchesTable) {
    // gamma = 4 pi k / lambda, the table of docs/snow-optics.md §2.2 (3 significant digits).
    const double nm[] = {400, 450, 500, 550, 600, 650, 700};
    const double gamma[] = {7.4e-4, 2.58e-3, 0.0148, 0.0523, 0.120, 0.2765, 0.521};
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(ice_absorption(nm[i]), gamma[i], 0.01 * gamma[i]) << nm[i];
    // Log-linear between table points: monotone, 100x more absorption at 650 than 450 nm.
    EXPECT_GT(ice_absorption(625), ice_absorption(600));
    EXPECT_LT(ice_absorption(625), ice_absorption(650));
    EXPECT_NEAR(ice_absorption(650) / ice_absorption(450), 107.0, 2.0);
    EXPECT_THROW(ice_absorption(800), std::invalid_argument);
}

TEST(SnowOptics, PresetExtinctionAndAlbedoMatchReferenceTable) {
    struct Row { const char* name; double sigma_t, a550, a650; };
    // docs/snow-optics.md §2.5; these albedos are rounded and approximate (coarse differs by 2e-3).
    const Row rows[] = {{"fresh", 3000, 0.989, 0.976}, {"fine", 4000, 0.987, 0.970},
                        {"rounded", 3000, 0.982, 0.958}, {"coarse", 1125, 0.963, 0.918}};
    for (const Row& r : rows) {
        PhysicalSnow p = snow_preset(r.name);
        MediumCoefficients m = physical_coefficients(p);
        EXPECT_DOUBLE_EQ(m.sigma_t.x, r.sigma_t) << r.name;
        auto at = [&](double nm) {
            double one_minus_omega = 2.0 * p.absorption_enhancement * ice_absorption(nm) / (kIceDensity * p.ssa);
            return diffuse_albedo_closed_form(1.0 - one_minus_omega, p.g);
        };
        EXPECT_NEAR(at(550), r.a550, 3e-3) << r.name;
        EXPECT_NEAR(at(650), r.a650, 3e-3) << r.name;
        // Channels: red absorbs most, blue least -> blue in deep light paths.
        EXPECT_LT(m.albedo.x, m.albedo.y);
        EXPECT_LT(m.albedo.y, m.albedo.z);
    }
}

TEST(SnowOptics, AbsorptionFormulaIsTheDocumentedOne) {
    PhysicalSnow p;
    p.density = 250; p.ssa = 30; p.absorption_enhancement = 1.4; p.g = 0.87;
    MediumCoefficients m = physical_coefficients(p);
    glm::dvec3 gamma = ice_absorption_rgb();
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(1.0 - m.albedo[c], 2.0 * 1.4 * gamma[c] / (kIceDensity * 30.0), 1e-15);
    EXPECT_DOUBLE_EQ(m.sigma_t.y, 250.0 * 30.0 / 2.0);
    EXPECT_EQ(m.g, 0.87);
}

TEST(SnowOptics, GrainRadiusIsEquivalentToSsa) {
    PhysicalSnow a = snow_preset("rounded"), b = a;
    b.grain_radius = 3.0 / (kIceDensity * a.ssa);
    b.ssa = 1.0;  // ignored when a radius is given
    MediumCoefficients ma = physical_coefficients(a), mb = physical_coefficients(b);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(ma.sigma_t[c], mb.sigma_t[c], 1e-9 * ma.sigma_t[c]);
        EXPECT_NEAR(ma.albedo[c], mb.albedo[c], 1e-15);
    }
}

TEST(SnowOptics, SootDarkensAndDustDarkensBlueMost) {
    PhysicalSnow clean = snow_preset("fresh"), soot = clean, dust = clean;
    soot.impurity = 1e-7;  // 100 ppb black carbon
    set_impurity_type(dust, "dust");
    dust.impurity = 1e-4;
    MediumCoefficients mc = physical_coefficients(clean), ms = physical_coefficients(soot),
                       md = physical_coefficients(dust);
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(ms.albedo[c], mc.albedo[c]);
        EXPECT_LT(md.albedo[c], mc.albedo[c]);
    }
    // Impurity absorption ~ lambda^-AAE: dust removes more in blue than red.
    double dust_blue = mc.albedo.z - md.albedo.z, dust_red = mc.albedo.x - md.albedo.x;
    EXPECT_GT(dust_blue, dust_red);
    // 100 ppb soot: sigma_imp = rho f MAC = 100 * 1e-7 * 7500 (550/549)^1 at green.
    double expected = 100.0 * 1e-7 * 7500.0 * (550.0 / 549.0) / mc.sigma_t.y;
    EXPECT_NEAR(mc.albedo.y - ms.albedo.y, expected, 1e-12);
}

TEST(SnowOptics, ArtistInversionFormula) {
    ArtistSnow a{glm::dvec3(0.5, 0.9, 0.99), glm::dvec3(1e-3, 2e-3, 4e-3), 0.6};
    MediumCoefficients m = artist_coefficients(a);
    for (int c = 0; c < 3; ++c) {
        double s = 4.20863 * a.color[c] - std::sqrt(9.59217 + 41.6808 * a.color[c] + 17.7126 * a.color[c] * a.color[c]) + 4.09712;
        EXPECT_NEAR(m.albedo[c], (1 - s * s) / (1 - 0.6 * s * s), 1e-12);
        EXPECT_DOUBLE_EQ(m.sigma_t[c], 1.0 / a.mfp[c]);
    }
    // c = 1 is allowed and clamped below 1 (finite walks).
    EXPECT_LE(artist_coefficients({glm::dvec3(1.0), glm::dvec3(1e-3), 0.0}).albedo.x, 0.999999);
}

namespace {
void expect_rejected(const PhysicalSnow& p, const std::string& param) {
    try {
        physical_coefficients(p);
        ADD_FAILURE() << "accepted bad " << param;
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("snow: " + param + " must be"), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(SnowOptics, BadPhysicalParametersRejectedNamingTheParameter) {
    PhysicalSnow p;
    p = {}; p.density = -10; expect_rejected(p, "density");
    p = {}; p.density = 0; expect_rejected(p, "density");
    p = {}; p.ssa = 0; expect_rejected(p, "ssa");
    p = {}; p.ssa = -3; expect_rejected(p, "ssa");
    p = {}; p.g = 1.0; expect_rejected(p, "g");
    p = {}; p.g = -1.0; expect_rejected(p, "g");
    p = {}; p.g = 1.5; expect_rejected(p, "g");
    p = {}; p.absorption_enhancement = 0; expect_rejected(p, "B");
    p = {}; p.impurity = -1e-9; expect_rejected(p, "impurity");
    p = {}; p.grain_radius = -1e-4; expect_rejected(p, "grain_radius");
    p = {}; p.density = std::nan(""); expect_rejected(p, "density");
    try {
        physical_coefficients([] { PhysicalSnow q; q.density = -10; return q; }());
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "snow: density must be in (0, 917] kg/m^3 (got -10)");
    }
}

TEST(SnowOptics, BadArtistParametersAndPresetsRejected) {
    EXPECT_THROW(artist_coefficients({glm::dvec3(0.5), glm::dvec3(1e-3), 1.0}), std::invalid_argument);
    EXPECT_THROW(artist_coefficients({glm::dvec3(0.5, 1.2, 0.5), glm::dvec3(1e-3), 0.0}), std::invalid_argument);
    EXPECT_THROW(artist_coefficients({glm::dvec3(0.5), glm::dvec3(1e-3, 0.0, 1e-3), 0.0}), std::invalid_argument);
    try {
        snow_preset("slush");
        ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("preset must be one of fresh, fine"), std::string::npos) << e.what();
    }
    for (auto& n : snow_preset_names()) EXPECT_NO_THROW(physical_coefficients(snow_preset(n))) << n;
}
