// The paint mask (docs/cover.md check 8) and its input checks.
#include "cover_scenes.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {
InputMesh masked_plane(int components) {
    InputMesh m = plane(4, 40);
    InputMesh::Attribute mask{"mask", uint32_t(components), {}};
    for (const auto& p : m.positions)
        for (int c = 0; c < components; ++c) mask.data.push_back(p.x < -0.01f ? 0.0f : (c == 0 ? 1.0f : 0.2f));
    m.attributes.push_back(mask);
    return m;
}
}  // namespace

// With cohesion (the default) the snow's edge at the painted boundary is
// rounded over the smoothing length L = cohesion * depth (screened Poisson:
// its influence decays as exp(-d / L)), so full depth is expected 3 L farther
// in, within 1 %; without it, exactly. No snow ever crosses into black.
TEST(CoverMask, NoSnowInBlackBeyondTheFeatherRadius) {
    for (int comps : {1, 3})
        for (double feather : {0.0, 0.3})
            for (double cohesion : {0.0, 0.5}) {
            SCOPED_TRACE(std::to_string(comps) + " components, feather " + std::to_string(feather) + ", cohesion " +
                         std::to_string(cohesion));
            CoverSettings s;
            s.spread_deg = 0;
            s.mask_feather = feather;
            s.sample_spacing = 0.05;
            s.cohesion = cohesion;
            const double rounded = 3 * cohesion * s.depth;
            std::vector<InputMesh> scene = {masked_plane(comps)};
            auto cov = compute_coverage(scene, s, nullptr);
            const auto& c = cov.surfaces[0];
            const double cell = 0.1;  // the painted grid's spacing: the mask boundary is resolved to it
            int black = 0, white = 0;
            for (size_t v = 0; v < c.positions.size(); ++v) {
                const double x = c.positions[v].x;
                if (x < -feather - cell) {
                    EXPECT_EQ(c.thickness[v], 0.0) << x;
                    ++black;
                }
                if (x > feather + cell + rounded) {
                    EXPECT_NEAR(c.thickness[v], s.depth, cohesion > 0 ? 0.01 * s.depth : 1e-6) << x;
                    ++white;
                }
            }
            EXPECT_GT(black, 100);
            EXPECT_GT(white, 100);
            // Half the plane is painted out: about half the mass.
            EXPECT_NEAR(cov.mass_on_targets_kg(), 0.5 * 100 * 0.1 * 16, 0.05 * 80);
        }
}

TEST(CoverMask, FeatherMakesAGradualEdge) {
    CoverSettings s;
    s.spread_deg = 0;
    s.mask_feather = 0.5;
    s.sample_spacing = 0.05;
    std::vector<InputMesh> scene = {masked_plane(1)};
    auto c = compute_coverage(scene, s, nullptr).surfaces[0];
    int partial = 0;
    for (size_t v = 0; v < c.positions.size(); ++v)
        if (c.thickness[v] > 0.01 && c.thickness[v] < 0.09) ++partial;
    EXPECT_GT(partial, 200) << "a feathered edge has intermediate depths";
}

TEST(CoverMask, WrongLengthOrComponentsNameTheAttribute) {
    InputMesh m = masked_plane(1);
    m.attributes[0].data.pop_back();
    std::vector<InputMesh> scene = {m};
    CoverSettings s;
    try {
        compute_coverage(scene, s, nullptr);
        FAIL() << "a short mask must be refused";
    } catch (const plugin::InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("mesh 'ground': attribute 'mask': expected 1681 values (one per vertex), got 1680"),
                  std::string::npos) << e.what();
    }
    scene[0] = masked_plane(1);
    scene[0].attributes[0].components = 2;
    EXPECT_THROW(compute_coverage(scene, s, nullptr), plugin::InvalidArgument);
}
