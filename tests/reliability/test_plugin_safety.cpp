// Plugins (issue 27, "Security" and "Crashes"): a scene names a plugin by
// name only, resolved in the trusted folders; a path in a scene is refused
// before the library is ever mapped (its constructor would run inside
// dlopen), unless the command line opts in. A plugin whose function table
// has NULL entries, or a truncated library, is refused at load instead of
// crashing the host (segfault in FrameBuilder::run, SIGBUS in the loader).
#include "harness.h"

using namespace reliability;

namespace {

std::string dummy_generator(const std::string& plugin) {
    return R"("generators": [{"plugin": ")" + plugin + R"(", "generator": "dummy"}])";
}

}  // namespace

TEST(PluginSafety, AScenePluginPathIsRefusedBeforeTheLibraryIsMapped) {
    const std::string dir = scratch("plugin_path");
    const std::string marker = dir + "/constructor_ran";
    const std::string scene = write_scene(dir, dummy_generator(SNOWFX_TEST_NULLFN));
    for (const std::string& cmd : {std::string("render"), std::string("generate")}) {
        SCOPED_TRACE(cmd);
        std::vector<std::string> args = {cmd, scene};
        if (cmd == "generate") args.insert(args.end(), {"--export", dir + "/x.ply"});
        else args.insert(args.end(), {"--progress", "none"});
        const Result r = snowfx(args, within(30, {{"SNOWFX_TEST_MARKER", marker}}));
        EXPECT_EQ(r.code, 3) << r.describe();
        EXPECT_TRUE(contains(r.err, "scene.json: /generators/0/plugin: plugin \"" SNOWFX_TEST_NULLFN "\": expected a plugin name"))
            << r.err;
        EXPECT_TRUE(contains(r.err, "--allow-plugin-paths")) << r.err;
        EXPECT_FALSE(fs::exists(marker)) << "the scene made snowfx run the library's code";
    }
    // Also relative paths and names with a slash or a dot.
    for (const char* p : {"./snowfx_nullfn.so", "../x", "snow.so", "a/b"}) {
        const Result r = snowfx({"render", write_scene(dir, dummy_generator(p)), "--progress", "none"});
        EXPECT_EQ(r.code, 3) << p << ": " << r.describe();
        EXPECT_TRUE(contains(r.err, "expected a plugin name")) << r.err;
    }
}

TEST(PluginSafety, APathLoadsOnlyWithTheCommandLineOptIn) {
    const std::string dir = scratch("plugin_opt_in");
    const std::string marker = dir + "/constructor_ran";
    const std::string scene = write_scene(dir, dummy_generator(SNOWFX_TEST_NULLFN));
    const Result r = snowfx({"render", scene, "--allow-plugin-paths", "--progress", "none"},
                            within(30, {{"SNOWFX_TEST_MARKER", marker}}));
    EXPECT_TRUE(fs::exists(marker)) << "--allow-plugin-paths did not load the library: " << r.describe();
    // It is then refused for its NULL functions (next test), not run.
    EXPECT_EQ(r.code, 3) << r.describe();
}

TEST(PluginSafety, NamesResolveInTheTrustedFolder) {
    const std::string dir = scratch("plugin_named");
    const std::string marker = dir + "/constructor_ran";
    const std::string scene = write_scene(dir, dummy_generator("nullfn"));
    const Result r = snowfx({"render", scene, "--progress", "none"},
                            within(30, {{"SNOWFX_TEST_MARKER", marker},
                                        {"SNOWFX_PLUGIN_DIR", fs::path(SNOWFX_TEST_NULLFN).parent_path().string()}}));
    EXPECT_TRUE(fs::exists(marker)) << r.describe();
}

TEST(PluginSafety, NullFunctionsInThePluginTableAreRefusedAtLoad) {
    const std::string dir = scratch("plugin_nullfn");
    const std::string scene = write_scene(dir, dummy_generator("nullfn"));
    const RunOptions o = within(30, {{"SNOWFX_PLUGIN_DIR", fs::path(SNOWFX_TEST_NULLFN).parent_path().string()}});
    for (const std::string& cmd : {std::string("render"), std::string("generate")}) {
        std::vector<std::string> args = {cmd, scene};
        if (cmd == "generate") args.insert(args.end(), {"--export", dir + "/x.ply"});
        const Result r = snowfx(args, o);
        EXPECT_EQ(r.signal, 0) << "crashed: " << r.describe();
        EXPECT_EQ(r.code, 3) << r.describe();
        EXPECT_TRUE(contains(r.err, "plugin function table has no generate function (NULL)")) << r.err;
    }
    const Result g = snowfx({"generators", "--plugin", SNOWFX_TEST_NULLFN});
    EXPECT_EQ(g.code, 5) << g.describe();  // a plugin error outside any scene
}

// Truncated copies of the real plugin, cut at several places.
TEST(PluginSafety, TruncatedPluginLibrariesAreRefusedBeforeDlopen) {
    const std::string dir = scratch("plugin_truncated");
    const std::string real = plugin_dir() + "/snowfx_snow.so";
    const std::string bytes = slurp(real);
    ASSERT_GT(bytes.size(), 100000u) << real;
    for (const double cut : {0.001, 0.25, 0.5, 0.9, 0.999}) {
        const std::string name = "cut" + std::to_string(int(cut * 1000));
        write_text(dir + "/snowfx_" + name + ".so", bytes.substr(0, size_t(double(bytes.size()) * cut)));
        const std::string scene = write_scene(dir + "/s", R"("generators": [{"plugin": ")" + name + R"(", "generator": "cover"}])");
        const Result r = snowfx({"render", scene, "--progress", "none"}, within(30, {{"SNOWFX_PLUGIN_DIR", dir}}));
        SCOPED_TRACE(name);
        EXPECT_EQ(r.signal, 0) << "crashed in the loader: " << r.describe();
        EXPECT_EQ(r.code, 3) << r.describe();
        EXPECT_TRUE(contains(r.err, "/generators/0/plugin: " + dir + "/snowfx_" + name + ".so: not a loadable plugin: "))
            << r.err;
    }
    // Not ELF at all, and a FIFO.
    write_text(dir + "/snowfx_text.so", "#!/bin/sh\necho hi\n");
    ASSERT_EQ(::mkfifo((dir + "/snowfx_fifo.so").c_str(), 0666), 0);
    for (const std::string& name : {std::string("text"), std::string("fifo")}) {
        const std::string scene = write_scene(dir + "/s", R"("generators": [{"plugin": ")" + name + R"(", "generator": "cover"}])");
        const Result r = snowfx({"render", scene, "--progress", "none"}, within(30, {{"SNOWFX_PLUGIN_DIR", dir}}));
        EXPECT_EQ(r.code, 3) << name << ": " << r.describe();
        EXPECT_TRUE(contains(r.err, "not a loadable plugin")) << r.err;
    }
}
