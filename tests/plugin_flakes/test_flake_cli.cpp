// `snowfx flake` end to end: the command loads the plugin through the C ABI,
// writes the image and the mesh, and rejects an unstable alpha naming it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

int run(const std::string& args, std::string* output = nullptr) {
    // One log per process: ctest runs these tests as parallel processes in
    // the same scratch folder, and a shared name let one truncate another's.
    const std::string log = std::string(SNOWFX_TEST_TMP) + "/flake_cli_" + std::to_string(getpid()) + ".log";
    const std::string cmd = std::string(SNOWFX_BIN) + " flake " + args + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    if (output) {
        std::ifstream in(log);
        output->assign(std::istreambuf_iterator<char>(in), {});
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string head(const std::string& path, size_t n) {
    std::ifstream in(path, std::ios::binary);
    std::string s(n, '\0');
    in.read(&s[0], std::streamsize(n));
    s.resize(size_t(in.gcount()));
    return s;
}

}  // namespace

TEST(FlakeCommand, WritesImageAndMeshFiles) {
    ASSERT_TRUE(fs::exists(SNOWFX_BIN)) << "the snowfx executable is missing: " << SNOWFX_BIN;
    const std::string dir = SNOWFX_TEST_TMP;
    const std::string png = dir + "/cli_flake.png", ply = dir + "/cli_flake.ply";
    fs::remove(png);
    fs::remove(ply);
    std::string out;
    ASSERT_EQ(run("--alpha 1 --beta 0.4 --gamma 0.001 --radius 40 --size 64 --budget 1000 -o " + png + " --mesh " + ply, &out), 0) << out;
    EXPECT_EQ(head(png, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(head(ply, 3), "ply");
    // The mesh fits its budget and uses most of it (12 symmetric wedges: a multiple of 12 triangles below it).
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex("\\((\\d+) triangles")) ) << out;
    const int triangles = std::stoi(m[1]);
    EXPECT_LE(triangles, 1000) << out;
    EXPECT_GT(triangles, 800) << out;
}

TEST(FlakeCommand, ContactSheetForVariations) {
    const std::string png = std::string(SNOWFX_TEST_TMP) + "/cli_sheet.png";
    std::string out;
    ASSERT_EQ(run("--radius 30 --variations 4 --size 32 -o " + png, &out), 0) << out;
    EXPECT_NE(out.find("(64x64, 4 flakes)"), std::string::npos) << out;  // 2 x 2 sheet
}

TEST(FlakeCommand, RejectsUnstableAlpha) {
    std::string out;
    EXPECT_EQ(run("--alpha 2.8 --radius 10 -o " + std::string(SNOWFX_TEST_TMP) + "/never.png", &out), 2);
    EXPECT_NE(out.find("alpha"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(std::string(SNOWFX_TEST_TMP) + "/never.png"));
}
