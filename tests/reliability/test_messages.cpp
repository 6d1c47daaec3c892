// The README's exit-code contract and the messages the audit found unclear
// (issue 27, "Exit codes and messages"): parameters a generator rejects name
// /generators/N/params/NAME (exit 3, was 5 without a path); an unknown view
// is found with the scene, not after the frame; ranges are printed; an empty
// --opt= value is not replaced by the next argument.
#include "harness.h"

using namespace reliability;

namespace {

std::string generator(const std::string& name, const std::string& params) {
    return R"("generators": [{"generator": ")" + name + R"(", "params": {)" + params + "}}]";
}

}  // namespace

TEST(Messages, ParametersAGeneratorRejectsNameTheirJsonPath) {
    const std::string dir = scratch("rejected_params");
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"cover", R"("fall_direction": [0, 0, 0], "rays": 2)", "/generators/0/params/fall_direction: expected a non-zero vector"},
        {"mold", R"("voxel_size": 0, "rays": 2)", "/generators/0/params/voxel_size: expected a number in [2e-05, 100], got 0"},
        {"accumulation", R"("time_step": 0, "resolution": 16, "pool": 10)", "/generators/0/params/time_step: "},
        {"grains", R"("grain_radius": 0)", "/generators/0/params/grain_radius: "},
    };
    for (const auto& [gen, params, needle] : cases) {
        SCOPED_TRACE(gen);
        const std::string scene = write_scene(dir, generator(gen, params));
        for (const std::string& cmd : {std::string("render"), std::string("generate")}) {
            std::vector<std::string> args = {cmd, scene};
            if (cmd == "generate") args.insert(args.end(), {"--export", dir + "/x.ply"});
            else args.insert(args.end(), {"--progress", "none"});
            const Result r = snowfx(args, within(60));
            EXPECT_EQ(r.code, 3) << cmd << ": " << r.describe();
            EXPECT_TRUE(contains(r.err, "scene.json: " + needle)) << cmd << ": " << r.err;
        }
    }
}

TEST(Messages, TheMoldsSmallestVoxelIsStatedNotOpenVdbsError) {
    const std::string scene = write_scene(scratch("mold_voxel"), generator("mold", R"("voxel_size": 1e-5, "rays": 2)"));
    const Result r = snowfx({"generate", scene, "--export", std::string(SNOWFX_TEST_TMP) + "/x.ply"});
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, "/generators/0/params/voxel_size: expected a number in [2e-05, 100], got 1e-05")) << r.err;
    EXPECT_FALSE(contains(r.err, "Non-zero scale values required")) << r.err;
}

TEST(Messages, AnUnknownViewIsAnInputErrorBeforeRendering) {
    const std::string dir = scratch("bad_view");
    const std::string scene = write_scene(dir);
    const Result r = snowfx({"render", scene, "-D", "render/view=Filmic", "--progress", "none"});
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, "scene.json: /render/view: unknown OCIO view \"Filmic\" (expected one of \"Standard\""))
        << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.exr")) << "the frame was rendered and kept without its preview";
    const Result farm = snowfx({"farm", "submit", scene, "-D", "render/view=Filmic", "--dry-run"});
    EXPECT_EQ(farm.code, 3) << farm.describe();
}

TEST(Messages, OutOfRangeNumbersSayTheRange) {
    const std::string scene = write_scene(scratch("range_text"));
    const Result r = snowfx({"render", scene, "-D", "camera/aperture=1e308", "--progress", "none"});
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, "/camera/aperture: expected a number in [0, 1e+300], got 1e+308")) << r.err;
}

TEST(Messages, AnEmptyInlineValueIsNotTheNextArgument) {
    const std::string scene = write_scene(scratch("spp_equals"));
    const Result r = snowfx({"render", "--spp=", scene});
    EXPECT_EQ(r.code, 2) << r.describe();
    EXPECT_TRUE(contains(r.err, "--spp= needs a value after '='")) << r.err;
    EXPECT_FALSE(contains(r.err, scene)) << "took the scene path as the value: " << r.err;
    const Result f = snowfx({"render", scene, "--skip-existing=yes"});
    EXPECT_EQ(f.code, 2) << f.describe();
}

// Every code of the README's contract, from the command line.
TEST(Messages, TheExitCodeContract) {
    const std::string dir = scratch("exit_codes");
    const std::string scene = write_scene(dir);
    const std::string furnace = std::string(SNOWFX_SOURCE_DIR) + "/tests/data/furnace_sphere.json";
    EXPECT_EQ(snowfx({"render", scene, "--progress", "none", "-o", dir + "/a.exr"}).code, 0);
    EXPECT_EQ(snowfx({"render", scene, "--progress", "none", "-o", dir + "/b.exr", "-D", "materials/ground/color=0.6"}).code, 0);
    EXPECT_EQ(snowfx({"compare", dir + "/b.exr", dir + "/a.exr"}).code, 1);       // a statistical test failed
    EXPECT_EQ(snowfx({"render", scene, "--bogus"}).code, 2);                        // usage
    EXPECT_EQ(snowfx({"render", dir + "/missing.json"}).code, 3);                   // scene/input
    fs::create_directories(dir + "/c.exr");
    EXPECT_EQ(snowfx({"render", scene, "--progress", "none", "-o", dir + "/c.exr"}).code, 4);  // output
    EXPECT_EQ(snowfx({"generators", "--plugin", SNOWFX_TEST_NULLFN}).code, 5);     // plugin error
    for (const int sig : {SIGINT, SIGTERM}) {
        RunOptions o = within(120);
        o.send_signal = sig;
        o.signal_after = 1.5;
        const Result r = snowfx({"render", furnace, "--spp", "100000", "--progress", "none", "-o", dir + "/s.exr"}, o);
        EXPECT_EQ(r.code, 128 + sig) << r.describe();
        EXPECT_TRUE(fs::exists(dir + "/s.partial.exr"));
    }
}
