#include "schemas.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

using namespace snowfx;

namespace {
const char* kScene = R"({"snowfx": 1, "render": {"spp": 4},
    "materials": {"m": {"type": "diffuse"}},
    "objects": [{"type": "box", "material": "m", "transform": {"scale": [1, 1, 1]}}]})";

Scene load(const std::vector<std::string>& defs) {
    std::vector<Override> o;
    for (auto& d : defs) o.push_back(parse_override(d));
    return load_scene_text(kScene, "s.json", "", test::fake_schemas(), o);
}

std::string error_of(const std::vector<std::string>& defs) {
    try {
        load(defs);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}
}  // namespace

TEST(Overrides, SetNumbersArraysAndStrings) {
    Scene s = load({"render/spp=64", "/objects/0/transform/scale=[2,3,4]", "render/output=out/x_##.exr"});
    EXPECT_EQ(s.render.spp, 64);
    EXPECT_EQ(s.objects[0].transform.scale, glm::dvec3(2, 3, 4));
    EXPECT_EQ(s.render.output, "out/x_##.exr");  // not JSON: taken as a string
}

TEST(Overrides, CreateMissingKeysAndSections) {
    Scene s = load({"camera={\"fov\": 20, \"position\": [0, 0, 9]}", "render/width=100"});
    EXPECT_EQ(s.render.width, 100);
    EXPECT_NEAR(s.camera.position.z, 9, 0);
    EXPECT_NEAR(s.camera.fov, 20 * snowfx::common::kPi / 180, 1e-12);
}

TEST(Overrides, AppendToArrays) {
    Scene s = load({"objects/-={\"type\": \"sphere\", \"material\": \"m\"}"});
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[1].kind, "sphere");
}

TEST(Overrides, AreValidatedLikeTheFile) {
    EXPECT_EQ(error_of({"render/spp=0"}), "s.json: /render/spp: expected an integer in [1, 16777216], got 0");
    EXPECT_EQ(error_of({"render/spp=many"}), "s.json: /render/spp: expected an integer in [1, 16777216], got a string");
    EXPECT_EQ(error_of({"render/spq=3"}).rfind("s.json: /render/spq: unknown key", 0), 0u);
}

TEST(Overrides, BadPathsNameTheOverride) {
    EXPECT_EQ(error_of({"lights/0/type=sun"}), "-D lights/0/type=sun: /lights does not exist");
    EXPECT_EQ(error_of({"objects/3/material=m"}), "-D objects/3/material=m: /objects/3 does not exist (the array has 1 elements)");
    EXPECT_EQ(error_of({"render/spp/x=1"}), "-D render/spp/x=1: /render/spp is the number 4, not an object or array");
    EXPECT_THROW(parse_override("noequals"), InputError);
    EXPECT_THROW(parse_override("=3"), InputError);
}
