// The snow level set written as an OpenVDB file opens in OpenVDB, holds one
// level-set FloatGrid at the voxel size asked for, and its zero crossing is
// the mesh's surface.
#include "mold_run.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <filesystem>

using namespace snowfx;
using namespace snowfx::test;

TEST(MoldVdb, TheWrittenLevelSetMatchesTheMesh) {
    const std::string path = std::string(SNOWFX_TEST_TMP) + "/mold_snow.vdb";
    std::filesystem::create_directories(SNOWFX_TEST_TMP);
    std::filesystem::remove(path);
    std::vector<InputMesh> scene = {plane(1, 2), box({-0.2f, 0, -0.2f}, {0.2f, 0.3f, 0.2f})};
    CoverSettings cs;
    cs.rays = 16, cs.sample_spacing = 0.03;
    auto cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    MoldSettings ms;
    ms.voxel_size = 0.015;
    ms.noise_amplitude = 0.01;  // the file holds the final, displaced level set
    ms.vdb_path = path;
    auto r = plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
    ASSERT_TRUE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

    openvdb::initialize();
    openvdb::io::File file(path);
    file.open();
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    ASSERT_EQ(grids->size(), 1u);
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[0]);
    ASSERT_TRUE(grid) << "a FloatGrid";
    EXPECT_EQ(grid->getName(), "snow");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    const openvdb::Vec3d vs = grid->voxelSize();
    EXPECT_DOUBLE_EQ(vs.x(), 0.015);
    EXPECT_DOUBLE_EQ(vs.y(), 0.015);
    EXPECT_DOUBLE_EQ(vs.z(), 0.015);

    const auto& mesh = r.mesh;
    ASSERT_GT(mesh.positions.size(), 100u);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(*grid);
    int checked = 0;
    for (size_t v = 0; v < mesh.positions.size(); v += mesh.positions.size() / 97) {
        const glm::vec3 p = mesh.positions[v];
        const double d = sampler.wsSample(openvdb::Vec3d(p.x, p.y, p.z));
        EXPECT_LT(std::abs(d), ms.voxel_size) << "vertex " << v;
        // A voxel outside along the normal is outside, a voxel inside is inside.
        const glm::vec3 n = mesh.normals[v];
        const glm::vec3 o = p + 1.5f * float(ms.voxel_size) * n, i = p - 1.5f * float(ms.voxel_size) * n;
        EXPECT_GT(sampler.wsSample(openvdb::Vec3d(o.x, o.y, o.z)), 0.0) << "vertex " << v;
        EXPECT_LT(sampler.wsSample(openvdb::Vec3d(i.x, i.y, i.z)), 0.0) << "vertex " << v;
        ++checked;
    }
    EXPECT_GE(checked, 97);
}

TEST(MoldVdb, AnUnwritablePathNamesTheParameter) {
    std::vector<InputMesh> scene = {plane(1, 2)};
    CoverSettings cs;
    cs.rays = 8, cs.sample_spacing = 0.05;
    auto cov = plugin::cover::compute_coverage(scene, cs, nullptr);
    MoldSettings ms;
    ms.voxel_size = 0.03;
    ms.vdb_path = std::string(SNOWFX_TEST_TMP) + "/no/such/folder/snow.vdb";
    try {
        plugin::mold::build_mold(cov, scene, ms, cs.depth, nullptr);
        FAIL() << "wrote into a missing folder";
    } catch (const plugin::OutputFailed& e) {  // SNOWFX_ERROR_OUTPUT: the host exits 4
        EXPECT_EQ(std::string(e.what()).rfind("vdb_path: " + ms.vdb_path + ": cannot write: ", 0), 0u) << e.what();
    }
}
