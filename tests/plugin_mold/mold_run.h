// Shared by the mold tests: cover + mold of a scene, and the closed-mesh check.
#pragma once

#include "../plugin_cover/cover_scenes.h"
#include "core/mesh.h"
#include "mold/mold.h"

#include <gtest/gtest.h>

namespace snowfx::test {

using plugin::cover::CoverSettings;
using plugin::mold::MoldSettings;

struct Molded {
    plugin::cover::Coverage cov;
    plugin::mold::MoldResult mold;
};

inline Molded run(const std::vector<InputMesh>& scene, double depth, double voxel, double noise = 0) {
    CoverSettings cs;
    cs.depth = depth;
    cs.spread_deg = 5;
    cs.rays = 16;
    cs.sample_spacing = 2 * voxel;
    MoldSettings ms;
    ms.voxel_size = voxel;
    ms.noise_amplitude = noise;
    ms.clump_amplitude = noise;
    ms.noise_frequency = 4 / depth;
    ms.seed = 3;
    Molded m;
    m.cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    m.mold = plugin::mold::build_mold(m.cov, scene, ms, depth, nullptr);
    return m;
}

inline void expect_closed(const plugin::OutMesh& m) {
    auto r = plugin::core::check_closed_mesh(m.positions, m.indices);
    EXPECT_GT(m.indices.size(), 0u);
    EXPECT_EQ(r.boundary_edges, 0u) << "watertight";
    EXPECT_EQ(r.nonmanifold_edges, 0u) << "2-manifold edges";
    EXPECT_EQ(r.nonmanifold_vertices, 0u) << "2-manifold vertices";
    EXPECT_EQ(r.misoriented_edges, 0u) << "consistently oriented";
    EXPECT_EQ(r.degenerate_triangles, 0u);
    EXPECT_GT(r.volume, 0) << "outward";
}

}  // namespace snowfx::test
