// The volume mold: closed 2-manifold oriented mesh, contact with the host,
// volume, determinism, scale, bad parameters (docs/cover.md checks 9, 10).
#include "mold_run.h"
#include "core/ray_scene.h"
#include "core/rng.h"
#include "mold/mold.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::mold::MoldSettings;

namespace {

// Inside test by ray parity (every crossing along +x counted).
bool inside(const plugin::core::RayScene& s, glm::vec3 p) {
    int crossings = 0;
    float t0 = 0;
    glm::vec3 d = glm::normalize(glm::vec3(1, 0.0123f, 0.0071f));  // avoid grazing edges
    for (int i = 0; i < 1000; ++i) {
        auto h = s.intersect(p, d, t0, 1e30f);
        if (!h.hit) break;
        ++crossings;
        t0 = h.t + 1e-6f;
    }
    return crossings % 2 == 1;
}

}  // namespace

TEST(Mold, FlatGroundIsAClosedSlabOfTheRightVolume) {
    std::vector<InputMesh> scene = {plane(2, 2)};
    auto m = run(scene, 0.1, 0.02);
    expect_closed(m.mold.mesh);
    // Rounded rims lose a little of the prism's h0 * area.
    EXPECT_NEAR(m.mold.volume_m3, 0.1 * 4.0, 0.06 * 0.4);
    // snow_depth on the top (away from the rims) is the cover depth.
    const auto& depth = m.mold.mesh.attributes.at(0);
    ASSERT_EQ(depth.name, "snow_depth");
    for (size_t v = 0; v < m.mold.mesh.positions.size(); ++v) {
        glm::vec3 p = m.mold.mesh.positions[v];
        if (std::abs(p.x) < 0.7f && std::abs(p.z) < 0.7f) {
            EXPECT_NEAR(depth.data[v], 0.1, 0.005);
        }
        EXPECT_GT(p.y, -0.02f) << "never a voxel below the ground";
    }
}

TEST(Mold, SnowSitsOnTheHostWithoutEnteringIt) {
    // A 1 x 0.5 x 1 block: snow on its top.
    const glm::vec3 lo(-0.5f, 0, -0.5f), hi(0.5f, 0.5f, 0.5f);
    std::vector<InputMesh> scene = {box(lo, hi)};
    const double voxel = 0.02;
    auto m = run(scene, 0.1, voxel);
    expect_closed(m.mold.mesh);
    const auto& mesh = m.mold.mesh;
    auto box_sdf = [&](glm::vec3 p) {  // analytic, independent of OpenVDB
        glm::vec3 c = 0.5f * (lo + hi), e = 0.5f * (hi - lo);
        glm::vec3 q = glm::abs(p - c) - e;
        return glm::length(glm::max(q, glm::vec3(0))) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
    };
    int underside = 0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3 p = mesh.positions[v];
        EXPECT_GT(box_sdf(p), -voxel) << "a vertex more than one voxel inside the host";
        if (mesh.normals[v].y < -0.9f && std::abs(p.x) < 0.4f && std::abs(p.z) < 0.4f) {
            EXPECT_NEAR(p.y, 0.5f, voxel) << "the underside lies on the host";
            ++underside;
        }
    }
    EXPECT_GT(underside, 100);
    // Volume inside the host: Monte Carlo over the host's top 10 cm (the only place it could be).
    plugin::core::RayScene rs;
    rs.add_mesh(mesh.positions, mesh.indices);
    rs.commit();
    const int n = 20000;
    int in = 0;
    for (int i = 0; i < n; ++i) {
        plugin::core::Rng rng(1, 99, i);
        glm::vec3 p(lo.x + rng.uniform(), 0.4f + 0.1f * rng.uniform(), lo.z + rng.uniform());
        in += inside(rs, p);
    }
    const double slab = 1.0 * 0.1 * 1.0;
    const double inside_volume = slab * in / n;  // resolution slab / n = 5e-6 m^3
    EXPECT_LT(inside_volume, 1e-3 * m.mold.volume_m3) << in << " of " << n << " samples inside the snow";
    // The check itself can see snow: points just above the top are inside it.
    int above = 0;
    for (int i = 0; i < 200; ++i) {
        plugin::core::Rng rng(2, 99, i);
        above += inside(rs, glm::vec3(-0.3f + 0.6f * rng.uniform(), 0.55f, -0.3f + 0.6f * rng.uniform()));
    }
    EXPECT_EQ(above, 200);
}

TEST(Mold, ThinPlateGetsNoSnowUnderneath) {
    std::vector<InputMesh> scene = {box({-0.5f, 1, -0.5f}, {0.5f, 1.04f, 0.5f}, "plate", 1)};
    const double voxel = 0.02;
    auto m = run(scene, 0.1, voxel);
    expect_closed(m.mold.mesh);
    for (const auto& p : m.mold.mesh.positions) EXPECT_GT(p.y, 1.04f - float(voxel)) << "snow below a 4 cm plate";
}

TEST(Mold, NoiseKeepsTheMeshClosedAndFollowsTheSeed) {
    std::vector<InputMesh> scene = {plane(1.5f, 2)};
    auto a = run(scene, 0.1, 0.02, 0.02);
    expect_closed(a.mold.mesh);
    auto smooth = run(scene, 0.1, 0.02, 0.0);
    EXPECT_NE(a.mold.mesh.positions.size(), smooth.mold.mesh.positions.size()) << "noise changes the surface";
    auto b = run(scene, 0.1, 0.02, 0.02);
    EXPECT_TRUE(a.mold.mesh.positions == b.mold.mesh.positions && a.mold.mesh.indices == b.mold.mesh.indices)
        << "same seed, same mesh";
}

TEST(Mold, IdenticalWhateverTheThreadCount) {
    std::vector<InputMesh> scene = {plane(2, 2), box({-0.3f, 0, -0.3f}, {0.3f, 0.4f, 0.3f})};
    Molded one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = run(scene, 0.1, 0.025, 0.01);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = run(scene, 0.1, 0.025, 0.01);
    }
    EXPECT_TRUE(one.mold.mesh.positions == two.mold.mesh.positions);
    EXPECT_TRUE(one.mold.mesh.indices == two.mold.mesh.indices);
    EXPECT_TRUE(one.mold.mesh.attributes[0].data == two.mold.mesh.attributes[0].data);
}

TEST(Mold, ScalesWithTheScene) {
    auto scene = [](float k) {
        std::vector<InputMesh> s = {plane(2 * k, 2), box(glm::vec3(-0.3f) * k, glm::vec3(0.3f) * k)};
        s[1].positions = s[1].positions;  // box already scaled
        for (auto& m : s) m.normals = plugin::core::vertex_normals(m.positions, m.indices);
        return s;
    };
    const float k = 2;
    auto a = run(scene(1), 0.1, 0.025);
    auto b = run(scene(k), 0.1 * k, 0.025 * k);
    EXPECT_NEAR(b.mold.volume_m3, k * k * k * a.mold.volume_m3, 0.01 * b.mold.volume_m3);
    EXPECT_NEAR(double(b.mold.mesh.indices.size()), double(a.mold.mesh.indices.size()),
                0.01 * double(a.mold.mesh.indices.size()));
}

TEST(Mold, BadVoxelSizeNamesTheParameter) {
    std::vector<InputMesh> scene = {plane(1, 1)};
    auto cov = plugin::cover::compute_coverage(scene, CoverSettings{}, nullptr);
    for (double v : {0.0, -0.01}) {
        MoldSettings ms;
        ms.voxel_size = v;
        try {
            plugin::mold::build_mold(cov, scene, ms, 0.1, nullptr);
            FAIL() << "voxel_size " << v << " accepted";
        } catch (const plugin::InvalidArgument& e) {
            EXPECT_EQ(std::string(e.what()).rfind("voxel_size: expected a voxel of at least", 0), 0u) << e.what();
        }
    }
    // Through the parameter table: below OpenVDB's smallest voxel fails the range.
    std::vector<plugin::ParamDef> table = plugin::mold::mold_params();
    snowfx_param_value v{};
    v.struct_size = sizeof v;
    v.name = "voxel_size", v.type = SNOWFX_PARAM_FLOAT, v.number[0] = 0;
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.param_count = 1, in.params = &v;
    EXPECT_THROW(plugin::Params::from_input(table, in), plugin::InvalidArgument);
    v.number[0] = -1;
    try {
        plugin::Params::from_input(table, in);
        FAIL();
    } catch (const plugin::InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()), "voxel_size: expected a value in [2e-05, 100], got -1");
    }
}

TEST(Mold, StackedBlocksKeepTheSnowOnTheLowerStep) {
    // A lantern's plinth: a wide block under a narrower one, both targets.
    std::vector<InputMesh> scene = {box({-0.475f, -0.155f, -0.475f}, {0.475f, 0.195f, 0.475f}, "plinth", 1),
                                    box({-0.3f, 0.195f, -0.3f}, {0.3f, 0.355f, 0.3f}, "base", 2)};
    auto m = run(scene, 0.06, 0.01);
    expect_closed(m.mold.mesh);
    int ring = 0, top = 0;
    for (size_t v = 0; v < m.mold.mesh.positions.size(); ++v) {
        const glm::vec3 p = m.mold.mesh.positions[v];
        if (m.mold.mesh.normals[v].y < 0.9f) continue;
        const float r = std::max(std::abs(p.x), std::abs(p.z));
        if (r > 0.33f && r < 0.44f && p.y > 0.2f && p.y < 0.3f) ++ring;
        if (r < 0.25f && p.y > 0.36f) ++top;
    }
    EXPECT_GT(top, 100) << "snow on the upper block";
    EXPECT_GT(ring, 100) << "snow on the lower block's exposed ring";
}
