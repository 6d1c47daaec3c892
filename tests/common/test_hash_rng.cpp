// The shared hash and random number generator (snowfx/common/hash.h, rng.h):
// SplitMix64 against the published reference outputs, the mixing hash's
// avalanche, and the uniformity of every way the project draws numbers.
#include "snowfx/common/hash.h"
#include "snowfx/common/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

using namespace snowfx::common;

namespace {

// Pearson's χ² of `counts` against equal expected counts.
double chi_square(const std::vector<double>& counts) {
    double n = 0;
    for (double c : counts) n += c;
    const double e = n / double(counts.size());
    double x2 = 0;
    for (double c : counts) x2 += (c - e) * (c - e) / e;
    return x2;
}

// χ² with k degrees of freedom has mean k and variance 2k; six standard
// deviations above the mean is beyond any fluctuation these fixed seeds give
// (tail probability < 1e-6 for the k used here) yet far below what a biased
// generator shows.
double chi_square_bound(size_t bins) {
    const double k = double(bins - 1);
    return k + 6 * std::sqrt(2 * k);
}

}  // namespace

TEST(SplitMix64, MatchesTheReferenceImplementation) {
    // Outputs of Vigna's splitmix64.c from state 1477776061723855037 (the
    // values the Rust rand_xoshiro crate checks its port against).
    SplitMix64 g(1477776061723855037ull);
    const uint64_t expected[] = {1985237415132408290ull, 2979275885539914483ull, 13511426838097143398ull,
                                 8488337342461049707ull, 15141737807933549159ull, 17093170987380407015ull};
    for (uint64_t e : expected) EXPECT_EQ(g.next_u64(), e);
}

TEST(SplitMix64, Mix64IsOneGeneratorStep) {
    // mix64(s) is the value a generator in state s returns next, for any state.
    for (uint64_t s : {0ull, 1ull, 1477776061723855037ull, ~0ull, 0x8000000000000000ull}) {
        SplitMix64 g(s);
        EXPECT_EQ(mix64(s), g.next_u64()) << s;
        EXPECT_EQ(g.state(), s + kSplitMixGamma);
    }
}

TEST(SplitMix64, FinaliserIsABijectionOnASample) {
    // Distinct inputs give distinct outputs (it is invertible: xorshifts and odd multipliers).
    std::vector<uint64_t> out;
    for (uint64_t i = 0; i < 100000; ++i) out.push_back(splitmix64_finalise(i * 0x10001ull));
    std::sort(out.begin(), out.end());
    EXPECT_EQ(std::adjacent_find(out.begin(), out.end()), out.end());
}

TEST(Mix64, AvalancheEveryInputBitFlipsHalfTheOutputBits) {
    // For random inputs, flipping input bit i flips output bit j with probability
    // 1/2 for every (i, j). Standard error of a frequency over n inputs is
    // sqrt(1/4n); allow 6 of them over the 4096 pairs.
    const int n = 4000;
    const double tol = 6 * std::sqrt(0.25 / n);
    for (const auto& [name, f] : std::vector<std::pair<const char*, std::function<uint64_t(uint64_t)>>>{
             {"mix64", [](uint64_t x) { return mix64(x); }},
             {"hash_combine(x, 7)", [](uint64_t x) { return hash_combine(x, 7); }},
             {"hash_combine(7, x)", [](uint64_t x) { return hash_combine(7, x); }},
             {"mix_seed(x, 1, 2, 3)", [](uint64_t x) { return mix_seed(x, 1, 2, 3); }}}) {
        std::vector<int> flips(64 * 64, 0);
        SplitMix64 inputs(12345);
        for (int k = 0; k < n; ++k) {
            const uint64_t x = inputs.next_u64(), hx = f(x);
            for (int i = 0; i < 64; ++i) {
                const uint64_t d = hx ^ f(x ^ (1ull << i));
                for (int j = 0; j < 64; ++j) flips[size_t(64 * i + j)] += int((d >> j) & 1);
            }
        }
        double worst = 0;
        for (int c : flips) worst = std::max(worst, std::fabs(double(c) / n - 0.5));
        EXPECT_LT(worst, tol) << name;
    }
}

TEST(Mix64, CountersHashToUniformFloats) {
    // The renderer and plugin seed per element with mix64(counter): consecutive
    // counters, near zero and far from it, must give uniform values.
    for (uint64_t base : {0ull, 1ull << 40, ~0ull - 1000000}) {
        std::vector<double> bins(256, 0);
        for (uint64_t i = 0; i < 256 * 400; ++i) bins[size_t(unit_float(mix64(base + i)) * 256)] += 1;
        EXPECT_LT(chi_square(bins), chi_square_bound(bins.size())) << base;
    }
}

TEST(HashCell, SpreadsNeighbouringCellsOverAPowerOfTwoTable) {
    // A 32^3 block of cells into 1024 buckets, at the origin, across it and far
    // away (the grains' hash grid indexes cells anywhere in the scene).
    for (int o : {0, -16, 1000000, -1000000}) {
        std::vector<double> bins(1024, 0);
        for (int z = 0; z < 32; ++z)
            for (int y = 0; y < 32; ++y)
                for (int x = 0; x < 32; ++x) bins[hash_cell(o + x, o + y, o + z) & 1023u] += 1;
        EXPECT_LT(chi_square(bins), chi_square_bound(bins.size())) << o;
    }
}

TEST(SplitMix64, UniformFloatDoubleAndBelowAreUniform) {
    for (uint64_t seed : {0ull, 42ull, ~0ull}) {
        SplitMix64 g(seed);
        std::vector<double> f(64, 0), d(64, 0), b(7, 0);
        for (int i = 0; i < 64 * 1000; ++i) {
            const float u = g.uniform();
            const double v = g.uniform_double();
            ASSERT_TRUE(u >= 0 && u < 1);
            ASSERT_TRUE(v >= 0 && v < 1);
            f[size_t(u * 64)] += 1;
            d[size_t(v * 64)] += 1;
            b[g.below(7)] += 1;
        }
        EXPECT_LT(chi_square(f), chi_square_bound(f.size())) << seed;
        EXPECT_LT(chi_square(d), chi_square_bound(d.size())) << seed;
        EXPECT_LT(chi_square(b), chi_square_bound(b.size())) << seed;
    }
}

TEST(SplitMix64, UnitValuesReachTheirEndsButNotOne) {
    EXPECT_EQ(unit_float(0), 0.0f);
    EXPECT_EQ(unit_double(0), 0.0);
    EXPECT_LT(unit_float(~0ull), 1.0f);
    EXPECT_LT(unit_double(~0ull), 1.0);
    EXPECT_EQ(unit_float(~0ull), 1.0f - 0x1.0p-24f);
    EXPECT_EQ(unit_double(~0ull), 1.0 - 0x1.0p-53);
}
