// The shared Perlin noise (snowfx/common/perlin.h), in both precisions:
// zero on the lattice, bounded, continuous with a continuous gradient, and its
// gradient at a lattice point (by finite differences) is one of Perlin's
// twelve cube-edge vectors. Checked near the origin, across it and far away.
#include "snowfx/common/perlin.h"
#include "snowfx/common/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

using snowfx::common::Perlin;
using snowfx::common::SplitMix64;

namespace {

const uint64_t kSeeds[] = {0, 42, ~0ull};
// Cell offsets: around the origin, negative, and far from it (the lattice
// wraps every 256 cells, so these exercise the wrap too).
const double kOffsets[] = {0, -3, 1000, -5000};

template <class T>
std::array<T, 3> central_gradient(const Perlin<T>& n, T x, T y, T z, T h) {
    return {(n.noise(x + h, y, z) - n.noise(x - h, y, z)) / (2 * h),
            (n.noise(x, y + h, z) - n.noise(x, y - h, z)) / (2 * h),
            (n.noise(x, y, z + h) - n.noise(x, y, z - h)) / (2 * h)};
}

}  // namespace

TEST(Perlin, ZeroAtEveryLatticePoint) {
    for (uint64_t seed : kSeeds) {
        const Perlin<double> nd(seed);
        const Perlin<float> nf(seed);
        for (double o : kOffsets)
            for (int i = -4; i <= 4; ++i)
                for (int j = -4; j <= 4; ++j) {
                    const double x = o + i, y = o - j, z = o + i * j;
                    EXPECT_EQ(nd.noise(x, y, z), 0.0) << x << " " << y << " " << z;
                    EXPECT_EQ(nf.noise(float(x), float(y), float(z)), 0.0f) << x << " " << y << " " << z;
                }
    }
}

TEST(Perlin, BoundedAndNotDegenerate) {
    // Improved noise with these gradients stays inside about [-1, 1]; a noise
    // whose range collapsed (a constant table) would fail the lower bound.
    for (uint64_t seed : kSeeds) {
        const Perlin<double> n(seed);
        SplitMix64 r(seed + 1);
        double lo = 0, hi = 0, sum = 0, sum2 = 0;
        const int count = 100000;
        for (int i = 0; i < count; ++i) {
            const double v = n.noise(400 * r.uniform_double() - 200, 400 * r.uniform_double() - 200,
                                     400 * r.uniform_double() - 200);
            lo = std::min(lo, v), hi = std::max(hi, v), sum += v, sum2 += v * v;
        }
        EXPECT_GE(lo, -1.1);
        EXPECT_LE(hi, 1.1);
        EXPECT_LT(lo, -0.5);
        EXPECT_GT(hi, 0.5);
        // Zero mean (gradients are symmetric): |mean| within 6 standard errors
        // (values of nearby points correlate; the points are ~4 cells apart, so
        // the plain standard error holds).
        const double mean = sum / count, sd = std::sqrt(sum2 / count - mean * mean);
        EXPECT_LT(std::fabs(mean), 6 * sd / std::sqrt(double(count))) << seed;
    }
}

TEST(Perlin, ContinuousWithAContinuousGradientAcrossCellFaces) {
    // Points just either side of a face x = k (and y, z): the values meet, and
    // so do the finite-difference gradients (the quintic fade makes the noise
    // C2; a wrong corner or fade would jump by ~0.1).
    const double e = 1e-5, h = 1e-6;  // h well above double rounding at |x| = 5000
    for (uint64_t seed : kSeeds) {
        const Perlin<double> n(seed);
        SplitMix64 r(seed + 2);
        for (double o : kOffsets)
            for (int i = 0; i < 200; ++i) {
                double p[3] = {o + 8 * r.uniform_double(), o + 8 * r.uniform_double(), o + 8 * r.uniform_double()};
                const int axis = i % 3;
                p[axis] = std::floor(p[axis]);  // on a face
                double a[3] = {p[0], p[1], p[2]}, b[3] = {p[0], p[1], p[2]};
                a[axis] -= e, b[axis] += e;
                EXPECT_NEAR(n.noise(a[0], a[1], a[2]), n.noise(b[0], b[1], b[2]), 20 * e);
                const auto ga = central_gradient(n, a[0], a[1], a[2], h);
                const auto gb = central_gradient(n, b[0], b[1], b[2], h);
                for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(ga[k], gb[k], 1e-3) << "axis " << axis << " component " << k;
            }
    }
}

TEST(Perlin, GradientAtALatticePointIsOneOfTheTwelveEdgeVectors) {
    // At a lattice point the fade's zero slope leaves only that corner's
    // gradient: (±1, ±1, 0) and its permutations. Central differences of step
    // h are exact to O(h^2) there.
    const double h = 1e-4;
    std::set<std::array<int, 3>> seen;
    for (uint64_t seed : kSeeds) {
        const Perlin<double> n(seed);
        for (double o : kOffsets)
            for (int i = 0; i < 6; ++i)
                for (int j = 0; j < 6; ++j)
                    for (int k = 0; k < 6; ++k) {
                        const auto g = central_gradient(n, o + i, o + j, o + k, h);
                        std::array<int, 3> gi{};
                        int nonzero = 0;
                        for (int c = 0; c < 3; ++c) {
                            gi[size_t(c)] = int(std::lround(g[size_t(c)]));
                            EXPECT_NEAR(g[size_t(c)], gi[size_t(c)], 1e-6);
                            EXPECT_LE(std::abs(gi[size_t(c)]), 1);
                            nonzero += gi[size_t(c)] != 0;
                        }
                        EXPECT_EQ(nonzero, 2);
                        seen.insert(gi);
                    }
    }
    EXPECT_EQ(seen.size(), 12u) << "every edge gradient is in use";
}

TEST(Perlin, FloatAndDoubleAreOneNoise) {
    // The same permutation in both precisions: they differ by float rounding only.
    for (uint64_t seed : kSeeds) {
        const Perlin<double> nd(seed);
        const Perlin<float> nf(seed);
        SplitMix64 r(seed + 3);
        for (int i = 0; i < 10000; ++i) {
            const float x = float(200 * r.uniform_double() - 100), y = float(200 * r.uniform_double() - 100),
                        z = float(200 * r.uniform_double() - 100);
            EXPECT_NEAR(nf.noise(x, y, z), nd.noise(x, y, z), 1e-4);
            EXPECT_NEAR(nf.fbm(x, y, z, 4), nd.fbm(x, y, z, 4), 1e-3);
        }
    }
}

TEST(Perlin, SeedsGiveDifferentFieldsAndTheLatticeRepeatsEvery256Cells) {
    const Perlin<double> a(1), b(2);
    int differ = 0;
    for (int i = 0; i < 100; ++i) {
        const double x = 0.37 * i + 0.1, y = 0.11 * i + 0.2, z = 0.53 * i + 0.3;
        differ += a.noise(x, y, z) != b.noise(x, y, z);
        EXPECT_NEAR(a.noise(x + 256, y - 512, z + 768), a.noise(x, y, z), 1e-9);
    }
    EXPECT_GT(differ, 90);
}

TEST(Perlin, FbmIsANormalisedSumOfOctaves) {
    for (uint64_t seed : kSeeds) {
        const Perlin<double> n(seed);
        SplitMix64 r(seed + 4);
        for (int i = 0; i < 2000; ++i) {
            const double x = 50 * r.uniform_double(), y = 50 * r.uniform_double(), z = 50 * r.uniform_double();
            EXPECT_EQ(n.fbm(x, y, z, 1), n.noise(x, y, z));
            EXPECT_EQ(n.fbm(x, y, z, 0), 0.0);
            // Two octaves, gain g: (n0 + g n1) / (1 + g), n1 at twice the frequency, shifted.
            const double g = 0.3;
            const double two = (n.noise(x, y, z) + g * n.noise(2 * x + 17.3, 2 * y + 5.1, 2 * z + 31.7)) / (1 + g);
            EXPECT_NEAR(n.fbm(x, y, z, 2, 2.0, g), two, 1e-12);
            const double v = n.fbm(x, y, z, 6, 2.0, 0.5);
            EXPECT_LE(std::fabs(v), 1.1);
        }
    }
}
