// The snowfx command as a user and a farm see it: help, exit codes, bad
// scenes, outputs, progress records, signals.
#include "scene/mesh_io.h"

#include "cli_run.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using cli_test::Result;
using cli_test::slurp;
using cli_test::tmp;
std::string scenes(const std::string& name) { return std::string(SNOWFX_TEST_DATA) + "/scenes/" + name; }

Result run(const std::string& args) { return cli_test::run_snowfx(args); }

fs::path fresh_dir(const std::string& name) {
    fs::path d = tmp(name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// Files a render left in `d`, outside the generator cache folder (.snowfx-cache/,
// which `render` keeps beside its outputs on purpose).
size_t file_count(const fs::path& d) {
    size_t n = 0;
    for (auto it = fs::recursive_directory_iterator(d); it != fs::recursive_directory_iterator(); ++it) {
        if (it->is_directory() && it->path().filename() == ".snowfx-cache") {
            it.disable_recursion_pending();
            continue;
        }
        n += it->is_regular_file();
    }
    return n;
}

}  // namespace

TEST(Cli, HelpAndUnknownCommands) {
    Result h = run("--help");
    EXPECT_EQ(h.code, 0);
    for (const char* c : {"render", "generate", "generators", "exit codes"}) EXPECT_NE(h.out.find(c), std::string::npos) << c;
    Result a = run("help render"), b = run("render --help");
    EXPECT_EQ(a.code, 0);
    EXPECT_EQ(a.out, b.out);
    EXPECT_NE(a.out.find("--frames SPEC"), std::string::npos);
    EXPECT_NE(run("generate --help").out.find("--export"), std::string::npos);
    Result u = run("rendr x.json");
    EXPECT_EQ(u.code, 2);
    EXPECT_NE(u.err.find("unknown command \"rendr\""), std::string::npos);
    EXPECT_EQ(run("").code, 2);
}

TEST(Cli, UsageErrorsExitTwo) {
    Result none = run("render");
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("missing SCENE"), std::string::npos);
    EXPECT_EQ(run("render " + scenes("good_minimal.json") + " --sp 3").code, 2);
    EXPECT_EQ(run("render " + scenes("good_minimal.json") + " --spp zero").code, 2);
    Result colon = run("render " + scenes("good_minimal.json") + " --frames 1-10:2");
    EXPECT_EQ(colon.code, 2);
    EXPECT_NE(colon.err.find("':' is ambiguous"), std::string::npos) << colon.err;
    EXPECT_EQ(run("render " + scenes("good_minimal.json") + " -o out.png").code, 2);
    EXPECT_EQ(run("render " + scenes("good_minimal.json") + " --progress loud").code, 2);
    Result outside = run("render " + scenes("good_minimal.json") + " --frames 5-9 -o " + tmp("never_####.exr"));
    EXPECT_EQ(outside.code, 2);
    EXPECT_NE(outside.err.find("no requested frame lies in the scene's range 1-1"), std::string::npos) << outside.err;
}

// Every malformed scene: exit 3, the JSON path in the message, no output.
TEST(Cli, MalformedScenesExitThreeAndWriteNothing) {
    int n = 0;
    for (auto& e : fs::directory_iterator(std::string(SNOWFX_TEST_DATA) + "/scenes")) {
        std::string name = e.path().filename().string();
        if (name.rfind("bad_", 0) != 0 || e.path().extension() != ".json") continue;
        fs::path out = fresh_dir("bad_out");
        Result r = run("render " + e.path().string() + " --progress none -o " + (out / "x_####.exr").string());
        EXPECT_EQ(r.code, 3) << name << ": " << r.err;
        fs::path expected = e.path().parent_path() / (e.path().stem().string() + ".expected");
        if (fs::exists(expected)) {
            std::string exp = slurp(expected.string());
            std::string json_path = exp.substr(0, exp.find(": "));
            EXPECT_NE(r.err.find(e.path().string() + ": " + json_path + ": "), std::string::npos) << name << ": " << r.err;
        }
        EXPECT_EQ(file_count(out), 0u) << name;
        EXPECT_TRUE(r.out.empty()) << name;
        ++n;
    }
    EXPECT_GE(n, 10);
}

TEST(Cli, RenderWritesExrAndPngAndSkipsExisting) {
    fs::path out = fresh_dir("render");
    std::string pattern = (out / "shot_####.exr").string();
    Result r = run("render " + scenes("good_minimal.json") + " --progress none -D render/spp=2 -o " + pattern);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + (out / "shot_0001.exr").string() + "\nwrote " + (out / "shot_0001.png").string() + "\n");
    EXPECT_TRUE(fs::exists(out / "shot_0001.exr"));
    EXPECT_TRUE(fs::exists(out / "shot_0001.png"));
    EXPECT_EQ(file_count(out), 2u);  // no temporary files left
    Result again = run("render " + scenes("good_minimal.json") + " --progress none --skip-existing -o " + pattern);
    EXPECT_EQ(again.code, 0);
    EXPECT_EQ(again.out, "");
    EXPECT_NE(again.err.find("exists, skipped"), std::string::npos);
}

TEST(Cli, FrameListsAndProgressRecords) {
    fs::path out = fresh_dir("frames");
    Result r = run("render " + scenes("good_minimal.json") + " -D render/frames=[1,6] --frames 2-6x2,9 --progress line -o " +
                   (out / "f_##.exr").string());
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"f_02.exr", "f_04.exr", "f_06.exr"}) EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_EQ(file_count(out), 6u);  // 3 EXR + 3 PNG; frame 9 lies outside the scene's range
    EXPECT_NE(r.err.find("1 of the requested frames lie outside"), std::string::npos);
    EXPECT_NE(r.out.find("PROGRESS frame=2 frame_pct=0.0 total_pct=0.0 elapsed="), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("PROGRESS frame=6 frame_pct=100.0 total_pct=100.0"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("ALF_PROGRESS"), std::string::npos) << "one format per run: " << r.out;
    Result a = run("render " + scenes("good_minimal.json") + " --progress alf -o " + (out / "a_#.exr").string());
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_NE(a.out.find("ALF_PROGRESS 0%\n"), std::string::npos) << a.out;
    EXPECT_NE(a.out.find("ALF_PROGRESS 100%\n"), std::string::npos) << a.out;
    EXPECT_EQ(a.out.find("PROGRESS frame="), std::string::npos) << a.out;
    Result j = run("render " + scenes("good_minimal.json") + " --progress json -o " + (out / "j_#.exr").string());
    ASSERT_EQ(j.code, 0);
    EXPECT_NE(j.out.find("{\"event\":\"wrote\",\"path\":\"" + (out / "j_1.exr").string() + "\"}"), std::string::npos) << j.out;
}

TEST(Cli, UnwritableOutputExitsFour) {
    fs::path ro = fresh_dir("readonly");
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    Result r = run("render " + scenes("good_minimal.json") + " --progress none -o " + (ro / "sub" / "x_#.exr").string());
    fs::permissions(ro, fs::perms::owner_all);
    if (geteuid() == 0) {
        EXPECT_EQ(r.code, 0);  // root ignores permissions: nothing to check here but success
    } else {
        EXPECT_EQ(r.code, 4) << r.err;
    }
    Result p = run("render " + scenes("good_minimal.json") + " --progress none -o /proc/snowfx/x_#.exr");
    EXPECT_EQ(p.code, 4) << p.err;
}

TEST(Cli, GenerateExportsSnowWithDepth) {
    fs::path out = fresh_dir("generate");
    Result r = run("generate " + scenes("good_minimal.json") + " --export " + (out / "snow.ply").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + (out / "snow.ply").string() + "\n");
    snowfx::TriangleMesh m = snowfx::read_mesh((out / "snow.ply").string());
    EXPECT_GT(m.triangle_count(), 0u);
    ASSERT_NE(m.attribute("snow_depth"), nullptr);
    Result obj = run("generate " + scenes("good_minimal.json") + " --export " + (out / "snow.obj").string());
    ASSERT_EQ(obj.code, 0) << obj.err;
    EXPECT_EQ(snowfx::read_mesh((out / "snow.obj").string()).triangle_count(), m.triangle_count());
    EXPECT_EQ(run("generate " + scenes("good_minimal.json")).code, 2);  // --export is required
}

TEST(Cli, GeneratorsPrintsTheSchema) {
    Result r = run("generators");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("generator cover"), std::string::npos);
    EXPECT_NE(r.out.find("depth"), std::string::npos);
    EXPECT_NE(r.out.find("name"), std::string::npos);
    EXPECT_EQ(run("plugin-info").out, r.out);
}

// SIGTERM during a frame: the partial frame goes to NAME.partial.exr, the
// final name is never written, and the exit code is 128 + 15.
TEST(Cli, SigtermFlushesAPartialFrame) {
    fs::path out = fresh_dir("signal");
    std::string exr = (out / "s_1.exr").string();
    fs::remove(tmp("signal.out"));
    fs::remove(tmp("signal.err"));
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        std::string o = tmp("signal.out"), e = tmp("signal.err");
        freopen(o.c_str(), "w", stdout);
        freopen(e.c_str(), "w", stderr);
        execl(SNOWFX_BIN, SNOWFX_BIN, "render", scenes("good_minimal.json").c_str(), "--progress", "line", "-D",
              "render/width=640", "-D", "render/height=360", "--spp", "100000", "-o", (out / "s_#.exr").c_str(), nullptr);
        _exit(127);
    }
    // Wait until the frame's rendering started (its first progress record), then stop it.
    auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(120)) {
        std::string o = slurp(tmp("signal.out"));
        if (o.find("PROGRESS frame=1 frame_pct=") != std::string::npos) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << slurp(tmp("signal.err"));
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << slurp(tmp("signal.err"));
    EXPECT_FALSE(fs::exists(exr));
    EXPECT_TRUE(fs::exists(out / "s_1.partial.exr")) << slurp(tmp("signal.err"));
    EXPECT_NE(slurp(tmp("signal.out")).find("wrote " + (out / "s_1.partial.exr").string() + "\n"), std::string::npos);
}

// The shipped scenes validate against the real renderer and plugin tables
// (a frame outside their range stops the command right after loading).
TEST(Cli, ShippedScenesValidate) {
    std::string dir = std::string(SNOWFX_SOURCE_DIR) + "/scenes/";
    Result d = run("render " + dir + "default.json --frames 999");
    EXPECT_EQ(d.code, 2) << d.err;
    EXPECT_NE(d.err.find("no requested frame lies in the scene's range 1-1"), std::string::npos) << d.err;
    for (const char* scan : {"dragon.json", "bunny.json"}) {
        Result r = run("render " + dir + scan + " --frames 999");
        bool have_assets = fs::exists(std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply") &&
                           fs::exists(std::string(SNOWFX_ASSETS_DIR) + "/bunny/bunny.ply");
        if (have_assets) {
            EXPECT_EQ(r.code, 2) << scan << ": " << r.err;
        } else {  // the scan is missing: the message says how to fetch it
            EXPECT_EQ(r.code, 3) << scan;
            EXPECT_NE(r.err.find("run scripts/fetch-assets.sh"), std::string::npos) << r.err;
        }
    }
    Result s = run("schema objects");
    EXPECT_EQ(s.code, 0);
    EXPECT_NE(s.out.find("object terrain"), std::string::npos);
}

// A scanned mesh that is missing names the fetch script.
TEST(Cli, MissingAssetNamesTheFetchScript) {
    Result r = run("render " + scenes("bad_mesh_missing.json") + " --progress none -o " + tmp("m_#.exr"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("run scripts/fetch-assets.sh"), std::string::npos) << r.err;
}
