// Ground: Perlin terrain and its separate colour octaves, mesh rasterisation,
// and the whiteness accumulator.
#include "accumulation/terrain.h"
#include "helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace snowfx::plugin::accumulation;

TEST(Terrain, PerlinHillsHaveTheRequestedScaleAndColoursStayInRange) {
    TerrainSettings t;
    t.size = 10;
    t.resolution = 64;
    t.height = 1.5;
    const Heightfield f = make_perlin_terrain(t, 4);
    const auto [lo, hi] = std::minmax_element(f.ground().begin(), f.ground().end());
    EXPECT_GT(*hi - *lo, 0.2 * t.height) << "flat terrain";
    EXPECT_LE(*hi, float(t.height));
    EXPECT_GE(*lo, -float(t.height));
    const auto colors = terrain_colors(t, f, 4);
    ASSERT_EQ(colors.size(), f.size());
    for (const glm::vec3& c : colors)
        for (int k = 0; k < 3; ++k) {
            ASSERT_GE(c[k], float(std::min(t.color_low[k], t.color_high[k])) - 1e-6f);
            ASSERT_LE(c[k], float(std::max(t.color_low[k], t.color_high[k])) + 1e-6f);
        }
    // Different seed, different hills.
    EXPECT_FALSE(make_perlin_terrain(t, 5).ground() == f.ground());
}

TEST(Terrain, RasterisedMeshesGiveTheHighestSurfaceFromAbove) {
    // A ground quad at y = 0 over [-1, 1]^2 and a sloped roof over
    // [-0.25, 0.25]^2 rising along x from 0.2 to 0.4.
    const std::vector<glm::vec3> ground{{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    const std::vector<uint32_t> gi{0, 2, 1, 0, 3, 2};
    const std::vector<glm::vec3> roof{{-0.25f, 0.2f, -0.25f}, {0.25f, 0.4f, -0.25f}, {0.25f, 0.4f, 0.25f}, {-0.25f, 0.2f, 0.25f}};
    const std::vector<uint32_t> ri{0, 2, 1, 0, 3, 2};
    const Heightfield f = rasterise_meshes({{&ground, &gi}, {&roof, &ri}}, 81, 0.0);
    EXPECT_NEAR(f.x0(), -1.0, 1e-6);
    EXPECT_NEAR(f.x1(), 1.0, 1e-6);
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double x = f.x0() + i * f.dx(), z = f.z0() + j * f.dx();
            const bool under_roof = std::fabs(x) <= 0.25 - 1e-6 && std::fabs(z) <= 0.25 - 1e-6;
            const double expect = under_roof ? 0.3 + 0.4 * x : 0.0;
            if (std::fabs(std::fabs(x) - 0.25) < 1e-3 || std::fabs(std::fabs(z) - 0.25) < 1e-3) continue;  // the roof edge
            ASSERT_NEAR(f.ground()[f.index(i, j)], expect, 1e-5) << "node " << i << "," << j;
        }
}

TEST(Whiteness, FourHitsTurnANodeWhite) {
    Heightfield f = test::flat_field(5, 1.0);
    const size_t k = f.index(2, 2);
    for (int h = 1; h <= 6; ++h) {
        f.add_hit(0.0, 0.0);  // exactly on node (2, 2)
        EXPECT_FLOAT_EQ(f.whiteness(k, 4.0), std::min(1.0f, h / 4.0f));
    }
    // A hit between nodes splits: four nodes a quarter each.
    Heightfield g = test::flat_field(5, 1.0);
    g.add_hit(0.5, 0.5);
    EXPECT_FLOAT_EQ(g.whiteness(g.index(2, 2), 1.0), 0.25f);
    EXPECT_FLOAT_EQ(g.whiteness(g.index(3, 3), 1.0), 0.25f);
}
