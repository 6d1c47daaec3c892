// Thin layers survive the mold (issue 5): a uniform layer 1.5 voxels thick,
// smoothed with a filter 2 voxels wide, on a plane and on a step. Before the
// fix the smoothing (done after the host was cut away) eroded any layer
// thinner than about twice the filter, and the lantern's plinth steps came
// out bare.
//
// Tolerances, derived:
//   * the top of a flat layer is a plane, which a Gaussian filter leaves where
//     it is; marching cubes places it within a small fraction of a voxel: top
//     vertices farther than the filter's support from a rim (OpenVDB's
//     gaussian(w) is four mean-filter passes of half-width w: 4 w voxels)
//     lie within 0.25 voxel of host + t;
//   * the volume loses at most the rounded rim: perimeter * t * filter support
//     (the whole t x support strip along the edge), plus 0.25 voxel of top
//     placement over the area.
#include "mold_run.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;

namespace {

constexpr double kVoxel = 0.01, kThin = 1.5 * kVoxel, kFilter = 2 * kVoxel, kSupport = 4 * kFilter;

Molded run_thin(const std::vector<InputMesh>& scene) {
    CoverSettings cs;
    cs.depth = kThin;
    cs.spread_deg = 0;  // exposure exactly 1 on flat faces: a uniform layer
    cs.rays = 1;
    cs.stability = false;
    cs.sample_spacing = 2 * kVoxel;
    MoldSettings ms;
    ms.voxel_size = kVoxel;
    ms.smoothing = kFilter;
    ms.point_radius = 0;  // the layer alone: no spheres
    Molded m;
    m.cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    m.mold = plugin::mold::build_mold(m.cov, scene, ms, cs.depth, nullptr);
    return m;
}

}  // namespace

TEST(MoldThin, AThinLayerOnAPlaneKeepsItsDepthAndVolume) {
    const float size = 1.0f;
    std::vector<InputMesh> scene = {plane(size, 2)};
    auto m = run_thin(scene);
    expect_closed(m.mold.mesh);
    size_t top = 0;
    for (size_t v = 0; v < m.mold.mesh.positions.size(); ++v) {
        const glm::vec3 p = m.mold.mesh.positions[v];
        if (std::abs(p.x) > 0.3f || std::abs(p.z) > 0.3f || m.mold.mesh.normals[v].y < 0.9f) continue;
        ++top;
        EXPECT_NEAR(p.y, kThin, 0.25 * kVoxel) << "the layer's top, away from the rims";
    }
    EXPECT_GT(top, 100u) << "a top face exists: the layer survived";
    const double area = double(size) * size, perimeter = 4.0 * size;
    EXPECT_NEAR(m.mold.volume_m3, kThin * area, perimeter * kThin * kSupport + 0.25 * kVoxel * area);
}

TEST(MoldThin, AThinLayerOnAStepKeepsBothTreads) {
    // A lantern plinth (wider treads): a wide block under a narrower one, both targets.
    std::vector<InputMesh> scene = {box({-0.6f, -0.155f, -0.6f}, {0.6f, 0.195f, 0.6f}, "plinth", 1),
                                    box({-0.3f, 0.195f, -0.3f}, {0.3f, 0.355f, 0.3f}, "base", 2)};
    auto m = run_thin(scene);
    expect_closed(m.mold.mesh);
    size_t ring = 0, upper = 0;
    for (size_t v = 0; v < m.mold.mesh.positions.size(); ++v) {
        const glm::vec3 p = m.mold.mesh.positions[v];
        if (m.mold.mesh.normals[v].y < 0.9f) continue;
        const float r = std::max(std::abs(p.x), std::abs(p.z));
        // The lower tread: between the upper block's foot and the plinth's rim, both beyond the filter.
        if (r > 0.3f + float(kSupport) && r < 0.6f - float(kSupport) && p.y > 0.1f && p.y < 0.3f) {
            ++ring;
            EXPECT_NEAR(p.y, 0.195 + kThin, 0.25 * kVoxel) << "the lower tread's layer";
        }
        if (r < 0.3f - float(kSupport) && p.y > 0.3f) {
            ++upper;
            EXPECT_NEAR(p.y, 0.355 + kThin, 0.25 * kVoxel) << "the upper tread's layer";
        }
    }
    EXPECT_GT(ring, 100u) << "snow on the lower block's exposed ring";
    EXPECT_GT(upper, 100u) << "snow on the upper block";
    // Volume: both treads' area at t, less at most the rims (perimeters 4 * 1.2 and 4 * 0.6, twice for the
    // lower tread's inner edge against the upper block's wall), a filter support wide.
    const double area = 1.2 * 1.2;
    const double rims = (4 * 1.2 + 2 * 4 * 0.6) * kThin * kSupport;
    EXPECT_NEAR(m.mold.volume_m3, kThin * area, rims + 0.25 * kVoxel * area);
}
