// Variations: deterministic, bounded offsets that keep the habit, streamed.
#include "flakes/flake_variations.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace snowfx::plugin::flakes;

namespace {
GrowthParams base() {
    GrowthParams p;
    p.alpha = 1.0; p.beta = 0.4; p.gamma = 0.001; p.radius = 50; p.seed = 42;
    return p;
}
}  // namespace

TEST(FlakeVariations, DeterministicBoundedAndDistinct) {
    VariationSpread s;
    const GrowthParams b = base();
    EXPECT_EQ(variation(b, s, 0).alpha, b.alpha);  // variation 0 is the base
    for (int i = 1; i < 50; ++i) {
        const GrowthParams v = variation(b, s, i), w = variation(b, s, i);
        EXPECT_EQ(v.alpha, w.alpha);
        EXPECT_EQ(v.beta, w.beta);
        EXPECT_EQ(v.gamma, w.gamma);
        EXPECT_EQ(v.seed, w.seed);
        EXPECT_LE(std::abs(v.alpha - b.alpha), s.alpha);
        EXPECT_LE(std::abs(v.beta - b.beta), s.beta);
        EXPECT_LE(std::abs(v.gamma / b.gamma - 1.0), s.gamma + 1e-12);
        EXPECT_NE(v.alpha, variation(b, s, i + 1).alpha);
    }
}

// The grown variations repeat bit for bit, differ from each other in their
// side branches, and keep the habit (fill fraction and step count close to the
// base, as docs/flakes.md says of α ± 0.001).
TEST(FlakeVariations, StreamedVariationsKeepHabitAndRepeat) {
    const GrowthParams b = base();
    VariationSpread s;
    std::vector<double> fill, fill2;
    std::vector<int> steps;
    std::vector<std::vector<uint8_t>> masks;
    auto collect = [&](std::vector<double>& f, bool keep) {
        for_each_variation(b, s, 5, [&](int, const FlakeField& field) {
            f.push_back(field.fill_fraction());
            if (!keep) return;
            steps.push_back(field.steps());
            std::vector<uint8_t> m;
            for (int q = -55; q <= 55; ++q)
                for (int r = -55; r <= 55; ++r) m.push_back(field.ice(q, r));
            masks.push_back(std::move(m));
        });
    };
    collect(fill, true);
    collect(fill2, false);
    EXPECT_EQ(fill, fill2);
    for (int i = 1; i < 5; ++i) {
        EXPECT_NEAR(fill[i], fill[0], 0.05) << "variation " << i;
        EXPECT_NEAR(double(steps[i]), double(steps[0]), 0.25 * steps[0]) << "variation " << i;
        EXPECT_NE(masks[i], masks[0]) << "variation " << i << " identical to the base";
    }
}

TEST(FlakeVariations, RejectsBadSpread) {
    VariationSpread s;
    s.alpha = -1;
    EXPECT_THROW(validate(s), std::exception);
}
