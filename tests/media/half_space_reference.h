// Reference reflectance of a semi-infinite, homogeneous, index-matched medium
// with a Henyey–Greenstein phase function, computed independently of the
// random walk by adding–doubling (van de Hulst 1980, "Multiple Light
// Scattering", ch. 4 and 5; Hansen & Travis 1974, Space Sci. Rev. 16, 527).
//
// Only the azimuthal mean (Fourier term m = 0) of the radiance is needed: the
// quantities below integrate the reflected radiance over azimuth. Directions
// are the N Gauss–Legendre nodes mu_i of (0, 1] (weights w_i) plus mu = 1
// with weight 0, so that the reflection towards the normal is computed too.
// An operator acting on the azimuth-averaged radiance I(mu') of one
// hemisphere is the matrix  X_ij = X(mu_i, mu_j) c_j  with c_j = 2 mu_j w_j
// (the cosine-weighted measure: a Lambertian reflector of albedo a has
// R = a); a layer's direct transmission is the diagonal exp(-tau / mu_i).
//
//  1. A layer of optical thickness d = 2^-22 scatters once (its single-
//     scattering reflection and transmission are exact; what it leaves out,
//     double scattering, is O(d^2) per layer, O(d) in the end):
//       R(mu, mu') = omega p_r(mu, mu') (1 - e^{-d (1/mu + 1/mu')}) / (4 (mu + mu'))
//       T(mu, mu') = omega p_t(mu, mu') (e^{-d/mu} - e^{-d/mu'}) / (4 (mu - mu'))
//     where p_r / p_t are the HG phase function averaged over azimuth at
//     cos Theta = -/+ mu mu' + sqrt(1-mu^2) sqrt(1-mu'^2) cos phi: closed form
//     with the complete elliptic integral of the second kind,
//       (1/2pi) int dphi (a - b cos phi)^{-3/2} = 2 E(k) / (pi (a - b) sqrt(a + b)),
//       a = 1 + g^2 -/+ 2 g mu mu', b = 2 |g| sqrt(1-mu^2) sqrt(1-mu'^2), k^2 = 2b/(a+b).
//  2. Doubling (two identical homogeneous layers, whose top and bottom
//     operators are the same):
//       R2 = R + T (1 - R R)^-1 R T,   T2 = T (1 - R R)^-1 T,
//     until the reflection stops changing (the deep layers no longer matter).
//     The error left by the starting layer is linear in d (it grows with the
//     path lengths, ~1/(1 - omega) free paths): Richardson extrapolation of
//     the results from d and d/4 removes it.
//  3. The directional albedo A(mu0) = sum_j R_0j (a row sum, by reciprocity)
//     is also the radiance seen from mu0 under a uniform sky of radiance 1;
//     the diffuse albedo is sum_i c_i A(mu_i).
// Checked against Chandrasekhar's isotropic values (H-function, 1950) and
// for convergence in N and d by test_half_space_reference.cpp.
#pragma once

#include <algorithm>
#include "snowfx/common/constants.h"
#include <cmath>
#include <stdexcept>
#include <vector>

namespace snowfx::media::testing {

struct HalfSpaceReflectance {
    double normal = 0;   // directional albedo at normal incidence (= pixel looking straight down)
    double diffuse = 0;  // albedo under uniform diffuse illumination
};

namespace half_space_detail {

using snowfx::common::kPi;

// Gauss–Legendre nodes and weights on (0, 1).
inline void gauss_legendre01(int n, std::vector<double>* x, std::vector<double>* w) {
    x->resize(size_t(n));
    w->resize(size_t(n));
    for (int i = 0; i < n; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = z;  // P_0, P_1 -> P_n by the recurrence
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        (*x)[size_t(i)] = 0.5 * (1 + z);
        (*w)[size_t(i)] = 1.0 / ((1 - z * z) * dp * dp);  // 2/((1-z^2) P'^2) on (-1,1), halved
    }
}

// HG phase function (normalised to 1 over the sphere / 4 pi) averaged over the
// relative azimuth; sign = -1 for reflection (mu, mu' in opposite hemispheres).
inline double hg_azimuthal_mean(double g, double mu, double mu2, double sign) {
    if (g == 0) return 1;
    const double a = 1 + g * g - 2 * g * sign * mu * mu2;
    const double b = 2 * std::abs(g) * std::sqrt(std::max(0.0, 1 - mu * mu)) * std::sqrt(std::max(0.0, 1 - mu2 * mu2));
    const double k = std::sqrt(std::min(1.0, 2 * b / (a + b)));
    return (1 - g * g) * 2 * std::comp_ellint_2(k) / (kPi * (a - b) * std::sqrt(a + b));
}

using Matrix = std::vector<double>;  // row-major n x n

inline Matrix multiply(const Matrix& a, const Matrix& b, int n) {
    Matrix c(size_t(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
            const double aik = a[size_t(i) * n + k];
            if (aik == 0) continue;
            for (int j = 0; j < n; ++j) c[size_t(i) * n + j] += aik * b[size_t(k) * n + j];
        }
    return c;
}

// Solves A X = B in place (B becomes X) by Gaussian elimination with partial pivoting.
inline void solve(Matrix a, Matrix* b, int n) {
    for (int col = 0; col < n; ++col) {
        int piv = col;
        for (int r = col + 1; r < n; ++r)
            if (std::abs(a[size_t(r) * n + col]) > std::abs(a[size_t(piv) * n + col])) piv = r;
        if (a[size_t(piv) * n + col] == 0) throw std::runtime_error("half-space reference: singular matrix");
        if (piv != col)
            for (int j = 0; j < n; ++j) {
                std::swap(a[size_t(piv) * n + j], a[size_t(col) * n + j]);
                std::swap((*b)[size_t(piv) * n + j], (*b)[size_t(col) * n + j]);
            }
        const double inv = 1.0 / a[size_t(col) * n + col];
        for (int r = 0; r < n; ++r) {
            if (r == col) continue;
            const double f = a[size_t(r) * n + col] * inv;
            if (f == 0) continue;
            for (int j = col; j < n; ++j) a[size_t(r) * n + j] -= f * a[size_t(col) * n + j];
            for (int j = 0; j < n; ++j) (*b)[size_t(r) * n + j] -= f * (*b)[size_t(col) * n + j];
        }
    }
    for (int r = 0; r < n; ++r) {
        const double inv = 1.0 / a[size_t(r) * n + r];
        for (int j = 0; j < n; ++j) (*b)[size_t(r) * n + j] *= inv;
    }
}


struct Layer {
    int n = 0;                 // directions: nodes, then the normal
    std::vector<double> c;     // cosine weights 2 mu w (0 for the normal)
    Matrix R, T;               // reflection and transmission operators
    double tau = 0;
};

// A layer of optical thickness 2^-log2_thin that scatters once.
inline Layer thin_layer(double omega, double g, int nodes, int log2_thin) {
    std::vector<double> mu, w;
    gauss_legendre01(nodes, &mu, &w);
    mu.push_back(1.0);  // the normal, weight 0: an output direction only
    w.push_back(0.0);
    Layer L;
    const int n = L.n = int(mu.size());
    L.c.resize(size_t(n));
    for (int i = 0; i < n; ++i) L.c[size_t(i)] = 2 * mu[size_t(i)] * w[size_t(i)];
    const double d = L.tau = std::ldexp(1.0, -log2_thin);
    L.R.assign(size_t(n) * n, 0.0);
    L.T.assign(size_t(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double mi = mu[size_t(i)], mj = mu[size_t(j)];
            const double r = omega * hg_azimuthal_mean(g, mi, mj, -1) * -std::expm1(-d * (1 / mi + 1 / mj)) / (4 * (mi + mj));
            // (e^{-d/mi} - e^{-d/mj}) / (mi - mj) without cancellation; d e^{-d/m} / m^2 at mi = mj.
            const double dt = mi == mj ? d * std::exp(-d / mi) / (mi * mi)
                                       : std::exp(-d / mj) * -std::expm1(-d * (1 / mi - 1 / mj)) / (mj - mi);
            const double t = omega * hg_azimuthal_mean(g, mi, mj, +1) * dt / 4;
            L.R[size_t(i) * n + j] = r * L.c[size_t(j)];
            L.T[size_t(i) * n + j] = t * L.c[size_t(j)] + (i == j ? std::exp(-d / mi) : 0.0);
        }
    return L;
}

// The layer stacked on a copy of itself: twice as thick.
inline void double_layer(Layer* L) {
    const int n = L->n;
    Matrix a = multiply(L->R, L->R, n);
    for (int i = 0; i < n * n; ++i) a[size_t(i)] = (i % (n + 1) == 0 ? 1.0 : 0.0) - a[size_t(i)];
    Matrix rt = multiply(L->R, L->T, n), tt = L->T;
    solve(a, &rt, n);  // (1 - RR)^-1 R T
    solve(a, &tt, n);  // (1 - RR)^-1 T
    const Matrix r2 = multiply(L->T, rt, n);
    for (int i = 0; i < n * n; ++i) L->R[size_t(i)] += r2[size_t(i)];
    L->T = multiply(L->T, tt, n);
    L->tau *= 2;
}

struct Fluxes { double normal_r = 0, normal_t = 0, diffuse_r = 0, diffuse_t = 0; };
constexpr int kHalfSpace = 1 << 30;  // log2_tau of the half-space

// Row sums are the directional albedos (reciprocity); the last row is the normal.
inline Fluxes fluxes(const Layer& L) {
    const int n = L.n;
    Fluxes f;
    for (int i = 0; i < n; ++i) {
        double r = 0, t = 0;
        for (int j = 0; j < n; ++j) r += L.R[size_t(i) * n + j], t += L.T[size_t(i) * n + j];
        f.diffuse_r += L.c[size_t(i)] * r;
        f.diffuse_t += L.c[size_t(i)] * t;
        if (i == n - 1) f.normal_r = r, f.normal_t = t;
    }
    return f;
}

// Without extrapolation: the starting layer 2^-log2_thin thick, doubled until the
// reflection stops changing (or `doublings` times when given).
inline Fluxes layer_fluxes(double omega, double g, int nodes, int log2_thin, int doublings = -1) {
    Layer L = thin_layer(omega, g, nodes, log2_thin);
    double previous = -1;
    for (int k = 0; k < (doublings >= 0 ? doublings : 400); ++k) {
        double_layer(&L);
        const double now = fluxes(L).normal_r;
        if (doublings < 0 && k > log2_thin && std::abs(now - previous) < 1e-15) break;
        previous = now;
    }
    return fluxes(L);
}

// The starting layer's error is linear in its thickness d: two solutions,
// from d and d/4, extrapolated to d = 0 (Richardson): (4 F(d/4) - F(d)) / 3.
inline Fluxes extrapolated(double omega, double g, int nodes, int log2_thin, int log2_tau) {
    const bool half_space = log2_tau == kHalfSpace;
    const Fluxes a = layer_fluxes(omega, g, nodes, log2_thin, half_space ? -1 : log2_tau + log2_thin);
    const Fluxes b = layer_fluxes(omega, g, nodes, log2_thin + 2, half_space ? -1 : log2_tau + log2_thin + 2);
    auto x = [](double fa, double fb) { return (4 * fb - fa) / 3; };
    return {x(a.normal_r, b.normal_r), x(a.normal_t, b.normal_t), x(a.diffuse_r, b.diffuse_r), x(a.diffuse_t, b.diffuse_t)};
}

}  // namespace half_space_detail

// The half-space (omega < 1).
inline HalfSpaceReflectance half_space_reflectance(double omega, double g, int nodes = 64, int log2_thin = 22) {
    using namespace half_space_detail;
    if (!(omega < 1)) throw std::invalid_argument("half_space_reflectance: omega must be < 1");
    const Fluxes f = extrapolated(omega, g, nodes, log2_thin, kHalfSpace);
    return {f.normal_r, f.diffuse_r};
}

// A slab of optical thickness 2^log2_tau: reflected and transmitted fractions
// (for checks of the operators: a conservative slab reflects or transmits all).
inline half_space_detail::Fluxes slab_fluxes(double omega, double g, int log2_tau, int nodes = 64, int log2_thin = 22) {
    return half_space_detail::extrapolated(omega, g, nodes, log2_thin, log2_tau);
}

}  // namespace snowfx::media::testing
