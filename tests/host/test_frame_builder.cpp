#include "host/frame_builder.h"
#include "host/turntable.h"
#include "scene/mesh_io.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <dlfcn.h>
#include <filesystem>

using namespace snowfx;
using namespace snowfx::host;

namespace {

SceneSchemas schemas(PluginRegistry& plugins) {
    static const ParamTable diffuse = {ParamRow::bounded_vec3("color", ParamType::Texture, {0.8, 0.8, 0.8}, 0, 1, "", "")};
    SceneSchemas s;
    s.material_types = [] { return std::vector<std::string>{"diffuse"}; };
    s.material = [](const std::string& t) { return t == "diffuse" ? &diffuse : nullptr; };
    s.light_types = [] { return std::vector<std::string>{}; };
    s.light = [](const std::string&) { return nullptr; };
    s.generator = [&plugins](const std::string& p, const std::string& g) -> const ParamTable& {
        return plugins.generator_params(p, g);
    };
    return s;
}

std::string scene_text(const std::string& mesh, const std::string& extra) {
    return R"({"snowfx": 1,
      "materials": {"stone": {"type": "diffuse"}, "snow": {"type": "diffuse", "color": 0.9}},
      "objects": [
        {"name": "block", "type": "box", "size": [1, 0.5, 1], "transform": {"translate": [0, 0.25, 0]}, "material": "stone"},
        {"name": "tri_a", "type": "mesh", "file": ")" + mesh + R"(", "material": "stone", "visible": false},
        {"name": "tri_b", "type": "mesh", "file": ")" + mesh + R"(", "material": "stone", "transform": {"translate": [5, 0, 0]}}
      ],
      "generators": [{"name": "snow", "generator": "cover", "targets": ["block"], "params": {"depth": 0.1, "rays": 4, "sample_spacing": 0.05}}])" +
           extra + "}";
}

std::string tri_file() {
    std::string path = std::string(SNOWFX_TEST_TMP) + "/tri.ply";
    TriangleMesh t;
    t.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};
    t.indices = {0, 1, 2};
    write_mesh(t, path);
    return path;
}

}  // namespace

TEST(FrameBuilder, ObjectsPlusGeneratorOutputs) {
    PluginRegistry plugins;
    Scene s = load_scene_text(scene_text(tri_file(), ""), "t.json", "", schemas(plugins), {});
    std::atomic<bool> cancel{false};
    HostServices services;
    services.cancel = &cancel;
    FrameBuilder b(s, plugins, services);
    FrameGeometry f = b.build(1);
    ASSERT_GE(f.meshes.size(), 4u);
    EXPECT_EQ(f.meshes[0].name, "block");
    EXPECT_EQ(f.meshes[0].object_id, 1u);
    EXPECT_FALSE(f.meshes[1].visible);  // inputs only
    // One mesh file, loaded once, shared by both objects.
    EXPECT_EQ(f.meshes[1].mesh.get(), f.meshes[2].mesh.get());
    EXPECT_EQ(f.meshes[2].placement.xf[3][0], 5.0f);
    // The cover's mesh carries snow_depth and takes the plugin's "snow" material.
    const MeshObject& snow = f.meshes[3];
    EXPECT_EQ(snow.material, "snow");
    EXPECT_EQ(snow.object_id, 4u);  // after the scene's 3 objects
    const VertexAttribute* depth = snow.mesh->attribute("snow_depth");
    ASSERT_NE(depth, nullptr);
    float top = 0;
    for (float d : depth->data) top = std::max(top, d);
    EXPECT_GT(top, 0.05f);  // the box's top faces the fall: it gets snow
    // Snow lies on the box top (y = 0.5), at most `depth` above it.
    float ymax = -1;
    for (auto& p : snow.mesh->positions) ymax = std::max(ymax, p.y);
    EXPECT_GT(ymax, 0.5f);
    EXPECT_LT(ymax, 0.5f + 0.1f * 1.05f);
    // A static generator runs once per process: frame 2 reuses frame 1's mesh.
    FrameGeometry f2 = b.build(2);
    EXPECT_EQ(f2.meshes[3].mesh.get(), snow.mesh.get());
    FrameGeometry g = b.generated(1);
    ASSERT_EQ(g.meshes.size(), f.meshes.size() - 3);
}

TEST(FrameBuilder, SnowTurnsWithATurntableObjectAndLoops) {
    PluginRegistry plugins;
    Scene s = load_scene_text(scene_text(tri_file(), R"(, "turntable": {"frames": 12, "degrees": 360, "target": "block"})"),
                              "t.json", "", schemas(plugins), {});
    FrameBuilder b(s, plugins);
    FrameGeometry f4 = b.build(4), f16 = b.build(16);
    glm::mat4 r = glm::mat4(turntable_rotation(s.turntable, turntable_angle(s.turntable, 1, 4)));
    EXPECT_EQ(f4.meshes[0].placement.xf, r * s.objects[0].transform.matrix());
    EXPECT_EQ(f4.meshes[3].placement.xf, r);                   // the snow made on the rest pose follows the block
    EXPECT_EQ(f4.meshes[2].placement.xf, f16.meshes[2].placement.xf);  // other objects stay
    EXPECT_EQ(f4.meshes[0].placement.xf, f16.meshes[0].placement.xf);  // frame N + frames == frame N
    EXPECT_EQ(f4.meshes[3].placement.xf, f16.meshes[3].placement.xf);
}

TEST(FrameBuilder, HideTargetsAndCancel) {
    PluginRegistry plugins;
    std::string text = scene_text(tri_file(), "");
    text.replace(text.find("\"params\""), 0, "\"hide_targets\": true, ");
    Scene s = load_scene_text(text, "t.json", "", schemas(plugins), {});
    std::atomic<bool> cancel{true};  // asked to stop before it starts
    HostServices services;
    services.cancel = &cancel;
    FrameBuilder b(s, plugins, services);
    EXPECT_THROW(b.build(1), GeneratorCancelled);
    cancel = false;
    FrameGeometry f = b.build(1);
    EXPECT_FALSE(f.meshes[0].visible);
}

// One trip per generator: a static generator's inputs are prepared once per
// process and go to the cache's hash and the run alike; frames after the
// first reuse the result; a second process with the cache only hashes.
TEST(FrameBuilder, StaticGeneratorRunsOncePerProcessAndTheCacheOnlyHashes) {
    void* so = dlopen(SNOWFX_TEST_COUNTING, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(so, nullptr) << "test plugin not built: " << SNOWFX_TEST_COUNTING << ": " << dlerror();
    auto calls = reinterpret_cast<void (*)(int*, int*)>(dlsym(so, "counting_calls"));
    auto reset = reinterpret_cast<void (*)()>(dlsym(so, "counting_reset"));
    ASSERT_TRUE(calls && reset);
    auto counts = [&] {
        int h = 0, g = 0;
        calls(&h, &g);
        return std::make_pair(h, g);
    };

    PluginRegistry plugins(true);  // the scene names the test plugin by path
    std::string text = scene_text(tri_file(), "");
    const std::string cover = R"("generator": "cover", "targets": ["block"], "params": {"depth": 0.1, "rays": 4, "sample_spacing": 0.05})";
    text.replace(text.find(cover), cover.size(),
                 std::string(R"("plugin": ")") + SNOWFX_TEST_COUNTING + R"(", "generator": "count", "targets": ["block"], "params": {"size": 2})");
    Scene s = load_scene_text(text, "t.json", "", schemas(plugins), {});

    reset();
    {
        FrameBuilder b(s, plugins);  // no cache
        for (int frame = 1; frame <= 3; ++frame) EXPECT_EQ(b.build(frame).meshes.size(), 4u);  // 3 objects + the output
        EXPECT_EQ(counts(), std::make_pair(0, 1)) << "(hashes, runs) without a cache";
    }
    HostServices cached;
    cached.cache_dir = std::string(SNOWFX_TEST_TMP) + "/one_trip_cache";
    std::filesystem::remove_all(cached.cache_dir);
    reset();
    {
        FrameBuilder b(s, plugins, cached);
        b.build(1), b.build(2);
        EXPECT_EQ(counts(), std::make_pair(1, 1)) << "(hashes, runs) on a cache miss";
    }
    reset();
    {
        FrameBuilder b(s, plugins, cached);  // as a second process would
        const FrameGeometry f = b.build(1);
        ASSERT_EQ(f.meshes.size(), 4u);
        EXPECT_EQ(f.meshes[3].mesh->triangle_count(), 1u);
        EXPECT_EQ(counts(), std::make_pair(1, 0)) << "(hashes, runs) on a cache hit";
    }
    dlclose(so);
}
