// The adding–doubling reference (half_space_reference.h) checked on its own,
// before the random walk is checked against it: Chandrasekhar's isotropic
// half-space values, energy conservation of conservative slabs for
// anisotropic phase functions, Beer–Lambert transmission of a pure absorber,
// and convergence in the number of directions.
#include "half_space_reference.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace snowfx::media::testing;

TEST(HalfSpaceReference, IsotropicMatchesChandrasekhar) {
    // omega, pixel looking straight down (= albedo at normal incidence), diffuse albedo: the
    // H-function values (Chandrasekhar 1950), to 6 decimals.
    const double cases[][3] = {{0.9, 0.414947, 0.478024}, {0.99, 0.752721, 0.794564}, {0.999, 0.912845, 0.929713}};
    for (const auto& c : cases) {
        const HalfSpaceReflectance r = half_space_reflectance(c[0], 0.0);
        EXPECT_NEAR(r.normal, c[1], 1e-6) << "omega " << c[0];
        EXPECT_NEAR(r.diffuse, c[2], 1e-6) << "omega " << c[0];
    }
}

TEST(HalfSpaceReference, ConservativeSlabsReflectOrTransmitEverything) {
    for (double g : {0.0, 0.5, 0.89})
        for (int log2_tau : {-2, 0, 3}) {
            const auto f = slab_fluxes(1.0, g, log2_tau);
            EXPECT_NEAR(f.normal_r + f.normal_t, 1.0, 1e-6) << "g " << g << " tau 2^" << log2_tau;
            EXPECT_NEAR(f.diffuse_r + f.diffuse_t, 1.0, 1e-6) << "g " << g << " tau 2^" << log2_tau;
            EXPECT_GT(f.normal_r, 0.0);
        }
}

TEST(HalfSpaceReference, PureAbsorberTransmitsBeerLambert) {
    for (int log2_tau : {-1, 0, 1}) {
        const double tau = std::ldexp(1.0, log2_tau);
        // Diffuse transmission 2 E3(tau), E3(tau) = int_0^1 mu exp(-tau / mu) dmu (Simpson).
        const int n = 20000;
        double e3 = 0;
        for (int i = 1; i < n; ++i) {
            const double mu = double(i) / n;
            e3 += (i % 2 ? 4 : 2) * mu * std::exp(-tau / mu);
        }
        e3 = (e3 + std::exp(-tau)) / (3.0 * n);
        const auto f = slab_fluxes(0.0, 0.5, log2_tau);
        EXPECT_NEAR(f.normal_t, std::exp(-tau), 1e-8) << "tau " << tau;
        EXPECT_NEAR(f.diffuse_t, 2 * e3, 1e-6) << "tau " << tau;
        EXPECT_NEAR(f.normal_r, 0.0, 1e-12);
    }
}

TEST(HalfSpaceReference, ConvergedInDirections) {
    // The directions resolve the phase function's forward peak up to g ~ 0.9 at the default
    // 64 nodes (g = 0.95 needs 128).
    for (double g : {0.5, 0.89}) {
        const HalfSpaceReflectance a = half_space_reflectance(0.99, g, 48), b = half_space_reflectance(0.99, g, 96);
        EXPECT_NEAR(a.normal, b.normal, 2e-6) << "g " << g;
        EXPECT_NEAR(a.diffuse, b.diffuse, 2e-6) << "g " << g;
    }
}
