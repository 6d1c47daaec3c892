// The mold's cost stays bounded: the narrow band and the sphere count do not
// follow the deepest vertex or the voxel size, a depth spike from a bad cover
// is clamped, and an absurd memory estimate is refused with a clear error.
#include "mold_run.h"
#include "mold/vdb_grid.h"
#include "snowfx/common/constants.h"

using namespace snowfx;
using namespace snowfx::test;

TEST(MoldBudget, SphereCountFollowsTheSnowNotTheVoxel) {
    std::vector<InputMesh> scene = {plane(2, 2)};
    auto coarse = run(scene, 0.1, 0.025);
    auto fine = run(scene, 0.1, 0.0125);
    // Four spheres per footprint pi r^2 with r = 0.5 * 0.1 m over the 4 m^2 plane.
    const double expected = 4.0 / (snowfx::common::kPi * 0.05 * 0.05) * 4.0;
    EXPECT_NEAR(double(coarse.mold.point_count), expected, 0.01 * expected);
    EXPECT_EQ(coarse.mold.point_count, fine.mold.point_count);
    expect_closed(fine.mold.mesh);
}

TEST(MoldBudget, ADepthSpikeIsClampedAndDoesNotWidenTheBand) {
    std::vector<InputMesh> scene = {plane(1, 2)};
    CoverSettings cs;
    cs.depth = 0.1, cs.rays = 16, cs.sample_spacing = 0.04;
    auto cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    MoldSettings ms;
    ms.voxel_size = 0.02;
    auto sane = plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
    // One vertex near the middle 74 m deep, as a broken stability step produced.
    auto& c = cov.surfaces.at(0);
    size_t mid = 0;
    for (size_t v = 0; v < c.positions.size(); ++v)
        if (glm::length(c.positions[v]) < glm::length(c.positions[mid])) mid = v;
    c.thickness[mid] = 74.0;
    auto spiked = plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
    EXPECT_EQ(spiked.clamped_vertices, 1u);
    EXPECT_EQ(sane.clamped_vertices, 0u);
    EXPECT_EQ(spiked.band_voxels, sane.band_voxels) << "the band does not follow the deepest vertex";
    expect_closed(spiked.mesh);
    float top = -1e30f;
    for (const auto& p : spiked.mesh.positions) top = std::max(top, p.y);
    // Clamped at the default limit, 10 x depth = 1 m (plus a sphere's jitter and a voxel).
    EXPECT_LT(top, 1.0f * (1 + float(ms.point_jitter)) + float(ms.voxel_size));
    // The clamped tent (1 m over one vertex's 4 cm ring, ~1.5e-3 m^3) barely changes the 0.1 m^3 slab.
    EXPECT_NEAR(spiked.volume_m3, sane.volume_m3, 0.03 * sane.volume_m3);
}

TEST(MoldBudget, AnAbsurdEstimateIsRefusedNamingTheParameter) {
    std::vector<InputMesh> scene = {plane(1, 2)};
    CoverSettings cs;
    cs.rays = 8, cs.sample_spacing = 0.05;
    auto cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    MoldSettings ms;
    ms.voxel_size = 0.01;
    ms.memory_limit_gb = 1e-4;  // 100 kB: the 1 m^2 slab at 1 cm needs more
    try {
        plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
        FAIL() << "a mold over the memory limit was built";
    } catch (const plugin::InvalidArgument& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("voxel_size: a mold at 0.01", 0), 0u) << what;
        EXPECT_NE(what.find("memory_limit_gb"), std::string::npos) << what;
    }
    ms.memory_limit_gb = 16;
    auto ok = plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
    EXPECT_GT(ok.estimated_bytes, 1e-4 * 1e9);
    EXPECT_LT(ok.estimated_bytes, 16e9);
    ms.depth_limit = -1;
    EXPECT_THROW(plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr), plugin::InvalidArgument);
}

TEST(MoldBudget, ALargeGroundCostsOnlyThePatchUnderTheSnow) {
    // Snow on a box only; the ground is an occluder (host) but not a target.
    auto scene = [](float ground) {
        std::vector<InputMesh> s = {plane(ground, 1), box({-0.25f, 0, -0.25f}, {0.25f, 0.3f, 0.25f})};
        s[0].flags = SNOWFX_MESH_OCCLUDER;
        return s;
    };
    auto near = run(scene(2), 0.1, 0.02);
    auto far = run(scene(40), 0.1, 0.02);  // 400 x the ground area
    const auto& hn = *near.mold.host->impl().grid;
    const auto& hf = *far.mold.host->impl().grid;
    EXPECT_LT(double(hf.activeVoxelCount()), 1.2 * double(hn.activeVoxelCount()))
        << "the host level set grew with ground that carries no snow";
    expect_closed(far.mold.mesh);
    EXPECT_NEAR(far.mold.volume_m3, near.mold.volume_m3, 0.01 * near.mold.volume_m3);
}
