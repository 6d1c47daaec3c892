// The "grains" generator through its parameter table: a closed snow block
// above a host box settles onto it; bad parameters are rejected by name.
#include "generator_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace snowfx::plugin;
using namespace grains_test;

namespace {

struct BoxMesh {
    std::vector<float> pos;
    std::vector<uint32_t> idx = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    BoxMesh(glm::vec3 c, glm::vec3 h) {
        for (int i = 0; i < 8; ++i) {
            glm::vec3 p = c + h * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
            pos.insert(pos.end(), {p.x, p.y, p.z});
        }
    }
    snowfx_mesh_in in(const char* name, uint32_t flags) const {
        snowfx_mesh_in m{};
        m.struct_size = sizeof m;
        m.name = name;
        m.flags = flags;
        const float id[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
        std::memcpy(m.transform, id, sizeof id);
        m.vertex_count = 8;
        m.positions = pos.data();
        m.triangle_count = 12;
        m.indices = idx.data();
        return m;
    }
};

Run run(std::vector<snowfx_param_value> params) {
    BoxMesh snow({0, 0.08f, 0}, {0.04f, 0.02f, 0.04f}), host({0, 0.03f, 0}, {0.06f, 0.03f, 0.06f});
    return run_grains({snow.in("snow", SNOWFX_MESH_TARGET), host.in("host", SNOWFX_MESH_OCCLUDER)}, params, 5);
}

}  // namespace

TEST(GrainsGenerator, SnowBlockSettlesOnTheHost) {
    auto r = run({num("grain_radius", 0.004), num("frames", 12, SNOWFX_PARAM_INT), text("output", "both")});
    ASSERT_EQ(r.error, "");
    ASSERT_EQ(r.out.points.size(), 1u);
    const auto& pts = r.out.points[0].xyzr;
    // The block is 8 x 4 x 8 cm; lattice 2.2 r = 8.8 mm, sites inside by r.
    EXPECT_GT(pts.size(), 100u);
    EXPECT_EQ(double(pts.size()), stat(r.out, "grain_count"));
    EXPECT_EQ(stat(r.out, "grains_lost"), 0.0);
    for (auto& g : pts) {
        EXPECT_FLOAT_EQ(g.w, 0.004f);
        EXPECT_GE(g.y - g.w, 0.06f - 0.002f) << "grain inside the host box";  // host top at 6 cm, voxel 2 mm
        EXPECT_LT(g.y, 0.10f);
    }
    EXPECT_EQ(r.out.points[0].material, "snow");
    ASSERT_EQ(r.out.meshes.size(), 1u);
    EXPECT_GT(r.out.meshes[0].indices.size(), 0u);
    ASSERT_EQ(r.out.meshes[0].attributes.size(), 1u);
    EXPECT_EQ(r.out.meshes[0].attributes[0].name, "snow_depth");
}

// The default output is the fused snow body alone; points only on request.
TEST(GrainsGenerator, FusedByDefaultPointsOnRequest) {
    auto fused = run({num("grain_radius", 0.004), num("frames", 2, SNOWFX_PARAM_INT)});
    ASSERT_EQ(fused.error, "");
    EXPECT_EQ(fused.out.points.size(), 0u);
    ASSERT_EQ(fused.out.meshes.size(), 1u);
    EXPECT_EQ(fused.out.meshes[0].name, "grains:fused");
    EXPECT_EQ(fused.out.meshes[0].material, "snow");
    EXPECT_GT(fused.out.meshes[0].indices.size(), 0u);
    auto points = run({num("grain_radius", 0.004), num("frames", 2, SNOWFX_PARAM_INT), text("output", "points")});
    ASSERT_EQ(points.error, "");
    EXPECT_EQ(points.out.meshes.size(), 0u);
    ASSERT_EQ(points.out.points.size(), 1u);
    EXPECT_EQ(double(points.out.points[0].xyzr.size()), stat(fused.out, "grain_count"));
}

// The parameter "avalanche" reaches the solver: the block's 90° sides are
// far steeper than any preset holds, so with the projection on it moves
// grains (stat avalanche_moves), with it off none; under repose "custom"
// (no preset angle) it has no effect.
TEST(GrainsGenerator, AvalancheParameterTurnsTheProjectionOnAndOff) {
    auto moves = [](std::vector<snowfx_param_value> extra) {
        std::vector<snowfx_param_value> p = {num("grain_radius", 0.004), num("frames", 12, SNOWFX_PARAM_INT)};
        p.insert(p.end(), extra.begin(), extra.end());
        auto r = run(p);
        EXPECT_EQ(r.error, "");
        return stat(r.out, "avalanche_moves");
    };
    EXPECT_GT(moves({num("avalanche", 1, SNOWFX_PARAM_BOOL)}), 0.0);
    EXPECT_EQ(moves({num("avalanche", 0, SNOWFX_PARAM_BOOL)}), 0.0);
    EXPECT_EQ(moves({text("repose", "custom"), num("avalanche", 1, SNOWFX_PARAM_BOOL)}), 0.0);
}

TEST(GrainsGenerator, BadParametersAreRejectedNamingTheParameter) {
    auto expect = [](std::vector<snowfx_param_value> p, const std::string& name) {
        auto r = run(p);
        EXPECT_NE(r.error.find(name), std::string::npos) << "error was: '" << r.error << "'";
    };
    expect({num("grain_radius", 0)}, "grain_radius");
    expect({num("grain_radius", -0.01)}, "grain_radius");
    expect({num("grain_radius", NAN)}, "grain_radius");
    expect({text("repose", "custom"), num("static_friction", -0.5)}, "static_friction");
    expect({text("repose", "custom"), num("kinetic_friction", 0.9), num("static_friction", 0.5)}, "kinetic_friction");
    expect({num("substeps", 0, SNOWFX_PARAM_INT)}, "substeps");
    expect({num("iterations", 0, SNOWFX_PARAM_INT)}, "iterations");
    expect({num("cohesion", NAN)}, "cohesion");
    expect({num("grain_radius", 1e-5)}, "grain_radius");  // far too many grains
    expect({num("sleep_time", -1)}, "sleep_time");
    expect({text("output", "spheres")}, "output");
    expect({text("source", "pour"), num("pour_rate", -1)}, "pour_rate");
}
