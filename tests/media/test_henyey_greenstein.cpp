// Henyey–Greenstein: density, CDF and sampling agree with each other and with
// the reference moments and backward fractions (docs/render-tests.md).
#include "media/henyey_greenstein.h"
#include "media/rng.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <vector>

using namespace snowfx::media;

namespace {

// Upper quantile of chi^2 with k degrees of freedom (Wilson–Hilferty), z in sigmas.
double chi2_quantile(int k, double z) {
    double a = 2.0 / (9.0 * k);
    double c = 1.0 - a + z * std::sqrt(a);
    return k * c * c * c;
}

struct Moments { double mean, mean_sq, backward, se_mean, se_sq, se_back; };

Moments sample_moments(double g, int n, uint64_t seed) {
    Rng rng(seed);
    double s1 = 0, s2 = 0, s3 = 0, s4 = 0, nb = 0;
    for (int i = 0; i < n; ++i) {
        glm::dvec3 w_in = sample_uniform_sphere(rng.uniform(), rng.uniform());
        glm::dvec3 w = hg_sample_direction(w_in, g, rng.uniform(), rng.uniform());
        double mu = glm::dot(w_in, w);
        s1 += mu; s2 += mu * mu; s3 += mu * mu * mu; s4 += mu * mu * mu * mu;
        nb += mu < 0.0 ? 1.0 : 0.0;
    }
    Moments m;
    m.mean = s1 / n; m.mean_sq = s2 / n; m.backward = nb / n;
    m.se_mean = std::sqrt((m.mean_sq - m.mean * m.mean) / n);
    m.se_sq = std::sqrt((s4 / n - m.mean_sq * m.mean_sq) / n);
    m.se_back = std::sqrt(m.backward * (1.0 - m.backward) / n);
    return m;
}

}  // namespace

TEST(HenyeyGreenstein, DensityIntegratesToOneAndMatchesCdf) {
    for (double g : {-0.7, 0.0, 0.3, 0.5, 0.8, 0.89, 0.95}) {
        // Midpoint rule on a grid fine enough for the g = 0.95 forward peak.
        const int n = 200000;
        double sum = 0.0;
        for (int i = 0; i < n; ++i) {
            double mu = -1.0 + (i + 0.5) * 2.0 / n;
            sum += hg_density_mu(mu, g) * 2.0 / n;
            if (i % 20000 == 0) {
                double h = 1e-6;
                double d = (hg_cdf_mu(std::min(mu + h, 1.0), g) - hg_cdf_mu(mu - h, g)) / (2 * h);
                EXPECT_NEAR(d, hg_density_mu(mu, g), 1e-5 * hg_density_mu(mu, g) + 1e-6) << "g=" << g;
            }
        }
        EXPECT_NEAR(sum, 1.0, 1e-5) << "g=" << g;
        EXPECT_NEAR(hg_cdf_mu(-1.0, g), 0.0, 1e-12);
        EXPECT_NEAR(hg_cdf_mu(1.0, g), 1.0, 1e-12);
    }
    EXPECT_NEAR(hg_pdf(0.3, 0.0), 1.0 / (4.0 * snowfx::common::kPi), 1e-12);  // isotropic: 1/(4 pi) sr^-1
}

TEST(HenyeyGreenstein, InverseCdfInvertsCdf) {
    for (double g : {-0.5, 0.0, 0.5, 0.89}) {
        for (double u = 0.0; u < 1.0; u += 0.0625) {
            double mu = hg_sample_mu(u, g);
            EXPECT_NEAR(hg_cdf_mu(mu, g), u, 1e-9) << "g=" << g << " u=" << u;
        }
    }
}

TEST(HenyeyGreenstein, BackwardFractionsMatchReference) {
    // Exact: P(mu < 0) = CDF(0).
    EXPECT_NEAR(hg_cdf_mu(0.0, 0.5), 0.170820, 1e-6);
    EXPECT_NEAR(hg_cdf_mu(0.0, 0.8), 0.050695, 1e-6);
    EXPECT_NEAR(hg_cdf_mu(0.0, 0.89), 0.025450, 1e-6);
    // Sampled through the direction construction (this also checks the sign convention).
    const double ref[] = {0.170820, 0.050695, 0.025450};
    const double gs[] = {0.5, 0.8, 0.89};
    for (int i = 0; i < 3; ++i) {
        Moments m = sample_moments(gs[i], 400000, 11 + i);
        EXPECT_NEAR(m.backward, ref[i], 4.0 * m.se_back) << "g=" << gs[i];
    }
}

TEST(HenyeyGreenstein, SampledMomentsAreGAndOnePlusTwoGSquaredOverThree) {
    for (double g : {-0.6, 0.0, 0.5, 0.85, 0.89}) {
        Moments m = sample_moments(g, 400000, 7);
        EXPECT_NEAR(m.mean, g, 4.0 * m.se_mean) << "g=" << g;
        EXPECT_NEAR(m.mean_sq, (1.0 + 2.0 * g * g) / 3.0, 4.0 * m.se_sq) << "g=" << g;
    }
}

TEST(HenyeyGreenstein, ChiSquareOverMuAndPhi) {
    // 32 equal-probability bins in mu (from the CDF) times 8 bins in phi
    // around w_in; expected counts are equal, so chi^2 has 255 dof.
    const int nmu = 32, nphi = 8, n = 512000;
    for (double g : {0.0, 0.5, 0.89, -0.3}) {
        std::vector<double> edges(nmu + 1);
        for (int i = 0; i <= nmu; ++i) {
            // Invert the CDF by bisection on [-1, 1] (independent of hg_sample_mu).
            double target = double(i) / nmu, lo = -1.0, hi = 1.0;
            for (int k = 0; k < 80; ++k) {
                double mid = 0.5 * (lo + hi);
                (hg_cdf_mu(mid, g) < target ? lo : hi) = mid;
            }
            edges[i] = 0.5 * (lo + hi);
        }
        edges[0] = -2.0; edges[nmu] = 2.0;
        std::vector<double> counts(nmu * nphi, 0.0);
        Rng rng(99);
        for (int s = 0; s < n; ++s) {
            glm::dvec3 w_in = sample_uniform_sphere(rng.uniform(), rng.uniform());
            glm::dvec3 w = hg_sample_direction(w_in, g, rng.uniform(), rng.uniform());
            glm::dvec3 t, b;
            orthonormal_basis(w_in, t, b);
            double mu = glm::dot(w, w_in);
            double phi = std::atan2(glm::dot(w, b), glm::dot(w, t)) + snowfx::common::kPi;
            int i = int(std::upper_bound(edges.begin(), edges.end(), mu) - edges.begin()) - 1;
            int j = std::min(int(phi / (2 * snowfx::common::kPi) * nphi), nphi - 1);
            counts[std::clamp(i, 0, nmu - 1) * nphi + j] += 1.0;
        }
        double expected = double(n) / (nmu * nphi), chi2 = 0.0;
        for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
        // Threshold at 4.5 sigma of the chi^2 distribution (p ~ 3e-6).
        EXPECT_LT(chi2, chi2_quantile(nmu * nphi - 1, 4.5)) << "g=" << g;
    }
}
