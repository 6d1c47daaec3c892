// The emitted snow mesh: closed, oriented, consistent with the coverage;
// scale invariance and determinism (docs/cover.md checks 9, 10).
#include "cover/cover_mesh.h"
#include "cover_scenes.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {
std::vector<InputMesh> lantern_like(float k = 1) {
    std::vector<InputMesh> s = {plane(4, 8), box({-0.3f, 0, -0.3f}, {0.3f, 0.8f, 0.3f}, "post", 2),
                                box({-0.6f, 0.8f, -0.6f}, {0.6f, 0.9f, 0.6f}, "roof", 3)};
    for (auto& m : s) scale_mesh(m, k), m.normals = plugin::core::vertex_normals(m.positions, m.indices);
    return s;
}
CoverSettings base(double depth = 0.1) {
    CoverSettings s;
    s.depth = depth;
    s.spread_deg = 10;
    s.rays = 32;
    s.sample_spacing = 0.04 * (depth / 0.1);  // scales with the scene in the scale test
    s.patch_thickness = 0.01 * (depth / 0.1); // (an optical length, absolute by default: scaled here too)
    return s;
}
}  // namespace

TEST(CoverMesh, IsWatertightOrientedAndHoldsTheCoveredVolume) {
    auto cov = compute_coverage(lantern_like(), base(), nullptr);
    double volume = 0;
    for (const auto& c : cov.surfaces) {
        auto m = plugin::cover::closed_cover_mesh(c, 1e-5);
        if (m.indices.empty()) continue;
        SCOPED_TRACE(m.name);
        auto r = plugin::core::check_closed_mesh(m.positions, m.indices);
        EXPECT_TRUE(r.watertight()) << r.boundary_edges << " boundary, " << r.nonmanifold_edges << " non-manifold edges";
        EXPECT_TRUE(r.oriented()) << r.misoriented_edges << " misoriented edges";
        EXPECT_EQ(r.degenerate_triangles, 0u);
        EXPECT_GT(r.volume, 0) << "outward oriented";
        volume += r.volume;
        ASSERT_EQ(m.attributes.size(), 1u);
        EXPECT_EQ(m.attributes[0].name, "snow_depth");
        EXPECT_EQ(m.attributes[0].data.size(), m.positions.size());
        EXPECT_EQ(m.source_object, int32_t(c.object_id));
    }
    // The prism volume equals sum(thickness * area) up to the dropped thin edge
    // and the curvature of the offset (a few percent here).
    EXPECT_NEAR(volume, cov.mass_on_targets_kg() / 100.0, 0.05 * cov.mass_on_targets_kg() / 100.0);
}

// Two runs: the settled snow without cohesion (its resting place is only
// defined to within the repose tolerance, see below), and cohesion (the
// smoothing and the patches) without stability, where every sample scales.
TEST(CoverMesh, ScalingSceneAndDepthScalesTheResult) {
    const float k = 3.0f;
    for (bool stability : {true, false}) {
    SCOPED_TRACE(stability ? "stability, no cohesion" : "cohesion, no stability");
    CoverSettings sa = base(0.1), sb = base(0.1 * k);
    sa.stability = sb.stability = stability;
    if (stability) sa.cohesion = sb.cohesion = 0;
    auto a = compute_coverage(lantern_like(1), sa, nullptr);
    auto b = compute_coverage(lantern_like(k), sb, nullptr);
    ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
    EXPECT_NEAR(b.mass_on_targets_kg(), a.mass_on_targets_kg() * k * k * k, 1e-3 * b.mass_on_targets_kg());
    for (size_t i = 0; i < a.surfaces.size(); ++i) {
        ASSERT_EQ(a.surfaces[i].positions.size(), b.surfaces[i].positions.size()) << "same resampling";
        // Samples exactly on a contact line (the post standing on the ground) may go
        // either way with float rounding; every other one scales exactly, except the
        // snow that slid and settled: its resting place depends on the order of tiny
        // moves (slopes settle anywhere within +-0.5 % of the repose slope), so it is
        // compared within a quarter of the sample spacing (check 10: within a voxel).
        size_t off = 0, n = a.surfaces[i].positions.size();
        const double settled_tol = 0.25 * b.sample_spacing;
        for (size_t v = 0; v < n; ++v) {
            const auto &sa = a.surfaces[i], &sb = b.surfaces[i];
            const double diff = std::abs(sb.thickness[v] - k * sa.thickness[v]);
            // (Loose snow that moved on from a vertex leaves an order-dependent rest too.)
            const bool moved = stability && (std::abs(sa.thickness[v] - sa.deposit[v]) > 1e-6 * sa.deposit[v] ||
                                             std::abs(sb.thickness[v] - sb.deposit[v]) > 1e-6 * sb.deposit[v]);
            if (moved || sa.thickness[v] > sa.deposit[v] * (1 + 1e-6) || sb.thickness[v] > sb.deposit[v] * (1 + 1e-6)) {
                EXPECT_LT(diff, settled_tol) << sa.name << " vertex " << v;
            } else {
                off += diff > 1e-4 * k * 0.1;
            }
        }
        EXPECT_LT(double(off), 0.005 * double(n)) << a.surfaces[i].name << ": " << off << " of " << n;
    }
    }
}

TEST(CoverMesh, SameSeedSameOutputOtherSeedOtherJitter) {
    CoverSettings s = base();
    s.seed = 5;
    auto a = compute_coverage(lantern_like(), s, nullptr);
    auto b = compute_coverage(lantern_like(), s, nullptr);
    s.seed = 6;
    auto c = compute_coverage(lantern_like(), s, nullptr);
    bool any_diff = false;
    for (size_t i = 0; i < a.surfaces.size(); ++i) {
        EXPECT_TRUE(a.surfaces[i].thickness == b.surfaces[i].thickness);
        any_diff |= a.surfaces[i].thickness != c.surfaces[i].thickness;
    }
    EXPECT_TRUE(any_diff);
}

// A patch whose triangles wind against their vertices' normals (a fold of a
// scan: the prism runs along the normals, so it comes out inside out) gives a
// shell that bounds its solid outward all the same, with its shading normals
// turned with it; next to a patch wound with its normals, which stays as it
// is. At the origin and 1e4 m out, in each coordinate plane.
TEST(CoverMesh, EveryShellBoundsItsSolidOutward) {
    for (double far : {0.0, 1e4})
        for (int axis = 0; axis < 3; ++axis) {
            SCOPED_TRACE("axis " + std::to_string(axis) + ", " + std::to_string(far) + " m out");
            plugin::cover::CoveredSurface c;
            c.name = "fold";
            // Two separate triangles in the plane normal to `axis`.
            auto at = [&](double u, double v) {
                glm::dvec3 p(far, far, far);
                p[(axis + 1) % 3] += u, p[(axis + 2) % 3] += v;
                return glm::vec3(p);
            };
            glm::vec3 n(0.0f);
            n[axis] = 1.0f;
            c.positions = {at(0, 0), at(0.1, 0), at(0, 0.1), at(0.5, 0), at(0.6, 0), at(0.5, 0.1)};
            c.normals.assign(6, n);
            c.support = c.normals;
            c.indices = {0, 1, 2, 3, 5, 4};  // the first with its normals, the second against them
            c.area.assign(6, 0.005 / 3);
            c.mask.assign(6, 1.0f);
            c.exposure.assign(6, 1.0f);
            c.deposit.assign(6, 0.02);
            c.thickness.assign(6, 0.02);
            auto m = plugin::cover::closed_cover_mesh(c, 1e-5);
            auto r = plugin::core::check_closed_mesh(m.positions, m.indices);
            EXPECT_TRUE(r.watertight() && r.oriented());
            ASSERT_EQ(m.positions.size(), 12u);  // tops of both, then bottoms
            // Each shell's volume, about its own first vertex.
            for (int shell = 0; shell < 2; ++shell) {
                double v6 = 0;
                const glm::dvec3 o(m.positions[3 * shell]);
                for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
                    if ((m.indices[f] % 6) / 3 != uint32_t(shell)) continue;
                    v6 += glm::dot(glm::dvec3(m.positions[m.indices[f]]) - o,
                                   glm::cross(glm::dvec3(m.positions[m.indices[f + 1]]) - o,
                                              glm::dvec3(m.positions[m.indices[f + 2]]) - o));
                }
                // 0.005 m^2 x 0.02 m. Every coordinate is rounded to half a
                // float step h of the largest coordinate (2^-10 m at 1e4 m):
                // the depth 0.02 and both 0.1 m legs by up to h/2 each.
                const double h = std::ldexp(1.0, std::ilogb(std::max(far, 0.6)) - 23);
                const double tol = 1e-4 * (h / 2) * (1 / 0.02 + 2 / 0.1);
                EXPECT_NEAR(v6 / 6, 1e-4, tol) << "shell " << shell;
                // The top's shading normals point out of the solid: along n.
                EXPECT_GT(glm::dot(m.normals[3 * shell], n), 0.99f) << "shell " << shell;
            }
        }
}
