// snowfx generate exports sphere points (grains): a binary PLY of one vertex
// element, x y z radius, that reads back as the generator made it.
#include "scene/mesh_io.h"

#include "cli_run.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using cli_test::Result;
using cli_test::slurp;

std::string scene(const std::string& name) { return std::string(SNOWFX_TEST_DATA) + "/scenes/" + name; }

// A scratch folder of its own (the tests run as parallel processes).
fs::path fresh_dir(const std::string& name) {
    fs::path d = fs::path(SNOWFX_TEST_TMP) / (name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// Its own generator cache: the runs must compute, not read each other's.
Result run(const fs::path& dir, const std::string& args) {
    return cli_test::run_snowfx(args, "SNOWFX_CACHE=" + (dir / "cache").string());
}

// The value the generator printed for a stat ("...: NAME = VALUE ...").
double printed_stat(const std::string& err, const std::string& name) {
    const size_t at = err.find(": " + name + " = ");
    if (at == std::string::npos) return -1;
    return std::atof(err.c_str() + at + name.size() + 5);
}

}  // namespace

// Output "both": the fused mesh goes to --export, the points to --points;
// the points file holds every grain (grain_count), x y z radius, no faces.
TEST(GeneratePoints, GrainsExportAsPlyPointsThatReadBack) {
    const fs::path d = fresh_dir("grain_points");
    const std::string mesh = (d / "snow.ply").string(), pts = (d / "grains.ply").string();
    Result r = run(d, "generate " + scene("good_grains_pour.json") + " --export " + mesh + " --points " + pts);
    ASSERT_EQ(r.code, 0) << r.err;
    const double count = printed_stat(r.err, "grain_count");
    ASSERT_GT(count, 100) << r.err;

    const std::string bytes = slurp(pts);
    const std::string header = bytes.substr(0, bytes.find("end_header"));
    EXPECT_NE(header.find("element vertex " + std::to_string(int(count)) + "\n"), std::string::npos) << header;
    EXPECT_NE(header.find("property float radius\n"), std::string::npos) << header;
    EXPECT_EQ(header.find("element face"), std::string::npos) << "a point set has no faces: " << header;

    const snowfx::TriangleMesh p = snowfx::read_mesh(pts);
    ASSERT_EQ(double(p.positions.size()), count);
    EXPECT_EQ(p.triangle_count(), 0u);
    const snowfx::VertexAttribute* radius = p.attribute("radius");
    ASSERT_NE(radius, nullptr);
    for (size_t i = 0; i < p.positions.size(); ++i) {
        ASSERT_FLOAT_EQ(radius->data[i], 0.004f) << "grain " << i;
        // On the block (top at y = 0.04) or fallen beside it, never inside it.
        const glm::vec3 q = p.positions[i];
        const bool over = std::abs(q.x) < 0.15f && std::abs(q.z) < 0.15f;
        if (over) {
            EXPECT_GT(q.y, 0.04f + 0.004f * 0.9f) << "grain " << i << " inside the block";
        }
    }
    EXPECT_GT(snowfx::read_mesh(mesh).triangle_count(), 0u) << "the fused mesh";

    // Output "points" alone: --export takes the points, byte for byte the same file.
    const std::string only = (d / "only.ply").string();
    Result q = run(d, "generate " + scene("good_grains_pour.json") + " -D generators/0/params/output=points --export " +
                          only);
    ASSERT_EQ(q.code, 0) << q.err;
    EXPECT_EQ(slurp(only), bytes) << "the same grains, written the same way";
    // OBJ cannot hold a radius.
    Result obj = run(d, "generate " + scene("good_grains_pour.json") +
                            " -D generators/0/params/output=points --export " + (d / "g.obj").string());
    EXPECT_EQ(obj.code, 3) << obj.err;
    EXPECT_NE(obj.err.find(".ply"), std::string::npos) << obj.err;
    // No points to write.
    Result none = run(d, "generate " + scene("good_grains_pour.json") + " -D generators/0/params/output=fused --points " +
                             (d / "none.ply").string());
    EXPECT_NE(none.code, 0);
    EXPECT_NE(none.err.find("no sphere points"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(d / "none.ply"));
}
