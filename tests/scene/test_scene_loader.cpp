#include "schemas.h"
#include "scene/mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <glm/gtc/constants.hpp>

using namespace snowfx;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& name) { return std::string(SNOWFX_TEST_DATA) + "/scenes/" + name; }

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::string s((std::istreambuf_iterator<char>(in)), {});
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
}

std::string load_error(const std::string& file, const std::vector<Override>& o = {}) {
    try {
        load_scene(file, test::fake_schemas(), o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(SceneLoader, GoodMinimalSceneLoads) {
    Scene s = load_scene(data("good_minimal.json"), test::fake_schemas());
    EXPECT_EQ(s.render.width, 32);
    EXPECT_EQ(s.render.spp, 1);
    ASSERT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[1].name, "block");
    EXPECT_EQ(s.objects[1].object_id, 2u);
    EXPECT_EQ(s.objects[1].shape.get_vec3("size"), glm::dvec3(1));
    EXPECT_DOUBLE_EQ(s.objects[2].shape.get_float("radius"), 0.3);
    EXPECT_EQ(s.objects[2].shape.get_int("segments"), 64);  // the table's default
    EXPECT_NEAR(s.camera.fov, 40 * glm::pi<double>() / 180, 1e-12);  // degrees in the file, radians inside
    ASSERT_EQ(s.generators.size(), 1u);
    EXPECT_EQ(s.generators[0].plugin, "snow");
    EXPECT_DOUBLE_EQ(s.generators[0].params.get_float("depth"), 0.05);
    EXPECT_EQ(s.generators[0].params.get_int("rays"), 8);
    EXPECT_EQ(s.generators[0].params.get_vec3("fall_direction"), glm::dvec3(0, -1, 0));  // the table's default
    EXPECT_EQ(s.generators[0].params.explicit_names, (std::vector<std::string>{"depth", "rays", "sample_spacing"}));
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].params.get_texture("color").value, glm::dvec3(0.5));
}

// Every data/bad_*.json fails with exactly the text of its .expected file.
TEST(SceneLoader, MalformedScenesGiveExactErrors) {
    int checked = 0;
    for (auto& entry : fs::directory_iterator(std::string(SNOWFX_TEST_DATA) + "/scenes")) {
        std::string name = entry.path().filename().string();
        if (name.rfind("bad_", 0) != 0 || entry.path().extension() != ".json") continue;
        std::string file = entry.path().string();
        std::string expected_file = entry.path().parent_path() / (entry.path().stem().string() + ".expected");
        std::string error = load_error(file);
        if (name == "bad_syntax.json") {
            EXPECT_EQ(error.rfind(file + ": invalid JSON: parse error at line 6, column 14: syntax error", 0), 0u) << error;
        } else {
            ASSERT_TRUE(fs::exists(expected_file)) << expected_file;
            std::string expected = read_text(expected_file);
            auto p = expected.find("${SOURCE_DIR}");
            if (p != std::string::npos) expected.replace(p, 13, SNOWFX_SOURCE_DIR);
            EXPECT_EQ(error, file + ": " + expected) << name;
        }
        ++checked;
    }
    EXPECT_GE(checked, 10);
}

TEST(SceneLoader, MissingFileSaysSo) {
    EXPECT_EQ(load_error("/nonexistent/scene.json"), "/nonexistent/scene.json: no such scene file");
}

TEST(SceneLoader, PathsResolveAgainstTheSceneFolder) {
    fs::path dir = fs::path(SNOWFX_TEST_TMP) / "resolve";
    fs::create_directories(dir / "meshes");
    TriangleMesh tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.indices = {0, 1, 2};
    write_mesh(tri, (dir / "meshes" / "tri.ply").string());
    std::string text = R"({"snowfx": 1, "materials": {"m": {"type": "diffuse"}},
        "objects": [{"type": "mesh", "file": "meshes/tri.ply", "material": "m"}]})";
    Scene s = load_scene_text(text, "x.json", dir.string(), test::fake_schemas());
    EXPECT_EQ(s.objects[0].file, (dir / "meshes" / "tri.ply").string());
}

TEST(SceneLoader, TexturesAcceptNumberColourImageAndNoise) {
    std::string text = R"({"snowfx": 1, "materials": {
        "a": {"type": "diffuse", "color": 0.25},
        "b": {"type": "diffuse", "color": [0.1, 0.2, 0.3]},
        "c": {"type": "diffuse", "color": {"image": "tex/wood.exr", "colorspace": "Linear Rec.709"}},
        "d": {"type": "diffuse", "color": {"noise": {"color_a": [0, 0, 0], "color_b": [1, 1, 1], "frequency": 3, "octaves": 2, "seed": 9}}}},
        "objects": [{"type": "box", "material": "a"}]})";
    const fs::path dir = fs::path(SNOWFX_TEST_TMP) / "textures";
    fs::create_directories(dir / "tex");
    std::ofstream(dir / "tex" / "wood.exr") << "x";  // read when rendering; it only has to exist
    Scene s = load_scene_text(text, "t.json", dir.string(), test::fake_schemas());
    EXPECT_EQ(s.material("a")->params.get_texture("color").value, glm::dvec3(0.25));
    EXPECT_EQ(s.material("b")->params.get_texture("color").value, glm::dvec3(0.1, 0.2, 0.3));
    const TextureDesc& c = s.material("c")->params.get_texture("color");
    EXPECT_EQ(c.kind, "image");
    EXPECT_EQ(c.path, (dir / "tex" / "wood.exr").string());
    EXPECT_EQ(c.colorspace, "Linear Rec.709");
    const TextureDesc& d = s.material("d")->params.get_texture("color");
    EXPECT_EQ(d.kind, "noise");
    EXPECT_EQ(d.octaves, 2);
    EXPECT_EQ(d.seed, 9u);
    EXPECT_DOUBLE_EQ(d.frequency, 3);
    // Noise colours are range-checked like constants.
    std::string bad = R"({"snowfx": 1, "materials": {"a": {"type": "diffuse", "color": {"noise": {"color_a": [2, 0, 0]}}}},
        "objects": [{"type": "box", "material": "a"}]})";
    try {
        load_scene_text(bad, "t.json", "", test::fake_schemas());
        FAIL();
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "t.json: /materials/a/color/noise/color_a/0: expected a number in [0, 1], got 2");
    }
}

TEST(SceneLoader, AttributeTexturesNameAVertexAttributeWithAFallback) {
    std::string text = R"({"snowfx": 1, "materials": {
        "a": {"type": "diffuse", "color": {"attribute": "color"}},
        "b": {"type": "diffuse", "color": {"attribute": "snow_depth", "fallback": [0.1, 0.2, 0.3]}},
        "c": {"type": "diffuse", "color": {"attribute": "whiteness", "fallback": 0.5}}},
        "objects": [{"type": "box", "material": "a"}]})";
    Scene s = load_scene_text(text, "t.json", "", test::fake_schemas());
    const TextureDesc& a = s.material("a")->params.get_texture("color");
    EXPECT_EQ(a.kind, "attribute");
    EXPECT_EQ(a.attribute, "color");
    // Without "fallback" the value is the parameter's own default (diffuse color 0.8).
    EXPECT_EQ(a.value, glm::dvec3(0.8));
    EXPECT_EQ(s.material("b")->params.get_texture("color").attribute, "snow_depth");
    EXPECT_EQ(s.material("b")->params.get_texture("color").value, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(s.material("c")->params.get_texture("color").value, glm::dvec3(0.5));

    auto error = [](const std::string& color) {
        std::string t = R"({"snowfx": 1, "materials": {"a": {"type": "diffuse", "color": )" + color +
                        R"(}}, "objects": [{"type": "box", "material": "a"}]})";
        try {
            load_scene_text(t, "t.json", "", test::fake_schemas());
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(error(R"({"attribute": "color", "scale": 2})"),
              "t.json: /materials/a/color/scale: unknown key (expected one of: attribute, fallback)");
    EXPECT_EQ(error(R"({"attribute": ""})"), "t.json: /materials/a/color/attribute: expected an attribute name, got an empty string");
    EXPECT_EQ(error(R"({"attribute": "color", "fallback": [0, 2, 0]})"),
              "t.json: /materials/a/color/fallback/1: expected a number in [0, 1], got 2");
    EXPECT_EQ(error(R"({"attribute": "color", "noise": {}})"),
              "t.json: /materials/a/color: expected a texture object with exactly one of \"image\", \"noise\" or \"attribute\"");
}

TEST(SceneLoader, TurntableWithoutFramesRendersOneCycle) {
    std::string text = R"({"snowfx": 1, "render": {}, "turntable": {"frames": 48, "degrees": 360, "target": "b"},
        "materials": {"m": {"type": "diffuse"}}, "objects": [{"name": "b", "type": "box", "material": "m"}]})";
    Scene s = load_scene_text(text, "t.json", "", test::fake_schemas());
    EXPECT_TRUE(s.turntable.enabled);
    EXPECT_EQ(s.render.frame_start, 1);
    EXPECT_EQ(s.render.frame_end, 48);
    EXPECT_NEAR(s.turntable.degrees_per_cycle, 2 * glm::pi<double>(), 1e-12);
}

TEST(SceneLoader, TransformMatrixScalesRotatesThenTranslates) {
    TransformDesc t;
    t.scale = {2, 2, 2};
    t.rotate = {0, glm::half_pi<double>(), 0};  // 90 deg about Y: +X -> -Z
    t.translate = {1, 2, 3};
    glm::vec4 p = t.matrix() * glm::vec4(1, 0, 0, 1);
    EXPECT_NEAR(p.x, 1, 1e-6);
    EXPECT_NEAR(p.y, 2, 1e-6);
    EXPECT_NEAR(p.z, 3 - 2, 1e-6);
}
