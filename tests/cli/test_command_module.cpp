// The snowfx executable and its command module (src/cli/command_module.h):
// `snowfx flake` writing a PNG never loads OpenImageIO or OpenColorIO, its
// PNG holds the pixels OpenImageIO's 8-bit writers store, the module's
// commands and formats are found through the executable, and a missing
// module is a one-line error that does not stop the executable's own commands.
#include <OpenImageIO/imageio.h>

#include "cli_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using cli_test::Result;
using cli_test::slurp;
using cli_test::tmp;

// `env` precedes the executable (e.g. "LD_DEBUG=libs").
Result run(const std::string& args, const std::string& env = "", const std::string& bin = SNOWFX_BIN) {
    return cli_test::run_snowfx(args, env, bin);
}

std::vector<float> read_pixels(const std::string& path, int& w, int& h) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return {};
    const OIIO::ImageSpec& spec = in->spec();
    w = spec.width;
    h = spec.height;
    std::vector<float> px(size_t(w) * h * spec.nchannels);
    if (spec.nchannels != 3 || !in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data())) return {};
    return px;
}

// LD_DEBUG=libs prints "find library=NAME [0]; searching" for each needed library.
bool loads(const std::string& ld_debug_output, const char* library) {
    return ld_debug_output.find(std::string("find library=") + library) != std::string::npos;
}

const char* kFlake = "flake --radius 40 --size 64 --budget 1000 --noise 0.01 --seed 3 --variations 3";

}  // namespace

TEST(CommandModule, FlakePngLoadsNeitherOiioNorOcio) {
    Result f = run(std::string(kFlake) + " -o " + tmp("module_flake.png"), "LD_DEBUG=libs");
    ASSERT_EQ(f.code, 0) << f.err;
    EXPECT_TRUE(loads(f.err, "libtbb")) << "LD_DEBUG=libs printed no library loads: " << f.err.substr(0, 500);
    EXPECT_FALSE(loads(f.err, "libOpenImageIO")) << "snowfx flake -o PNG loaded OpenImageIO";
    EXPECT_FALSE(loads(f.err, "libOpenColorIO")) << "snowfx flake -o PNG loaded OpenColorIO";
    EXPECT_EQ(f.err.find("snowfx_commands.so"), std::string::npos) << "snowfx flake -o PNG loaded the command module";
    // A command of the module does load it (and OIIO with it).
    Result r = run("render --help", "LD_DEBUG=libs");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(loads(r.err, "libOpenImageIO"));
}

// The PNG (libpng) holds what OIIO's 8-bit TIFF writer stores for the same
// sRGB values, and both are the 8-bit sRGB encoding of the EXR's linear values.
TEST(CommandModule, FlakePngEqualsTheOiioWritersPixels) {
    const std::string png = tmp("module_same.png"), tif = tmp("module_same.tif"), exr = tmp("module_same.exr");
    for (const std::string& f : {png, tif, exr}) {
        fs::remove(f);
        Result r = run(std::string(kFlake) + " -o " + f);
        ASSERT_EQ(r.code, 0) << f << ": " << r.err;
    }
    int w = 0, h = 0, wt = 0, ht = 0, we = 0, he = 0;
    const std::vector<float> a = read_pixels(png, w, h), b = read_pixels(tif, wt, ht), lin = read_pixels(exr, we, he);
    ASSERT_FALSE(a.empty()) << png;
    ASSERT_FALSE(b.empty()) << tif;
    ASSERT_FALSE(lin.empty()) << exr;
    ASSERT_EQ(w, 128);  // 3 flakes of 64 px: a 2 x 2 sheet
    ASSERT_EQ(h, 128);
    ASSERT_EQ(wt, w);
    ASSERT_EQ(we, w);
    size_t differ = 0, off_srgb = 0, grey_levels = 0;
    std::vector<bool> seen(256, false);
    for (size_t i = 0; i < a.size(); ++i) {
        differ += a[i] != b[i];
        const float x = std::clamp(lin[i], 0.0f, 1.0f);
        const float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
        off_srgb += std::abs(a[i] * 255.0f - std::round(s * 255.0f)) > 0.01f;
        const int level = int(std::lround(a[i] * 255.0f));
        grey_levels += !seen[level];
        seen[level] = true;
    }
    EXPECT_EQ(differ, 0u) << "PNG and TIFF values differ";
    EXPECT_EQ(off_srgb, 0u) << "PNG values are not the 8-bit sRGB encoding of the EXR's";
    EXPECT_GT(grey_levels, 20u) << "the image is not a shaded flake";
}

TEST(CommandModule, HelpListsTheExecutablesAndTheModulesCommands) {
    Result h = run("--help");
    ASSERT_EQ(h.code, 0) << h.err;
    for (const char* c : {"  flake ", "  render ", "  schema ", "  compare ", "  stats "})
        EXPECT_NE(h.out.find(c), std::string::npos) << c << "\n" << h.out;
}

// Without the module: the executable's commands still run; a command or a
// format of the module fails with one line naming the module, exit 5, no output.
TEST(CommandModule, MissingModuleIsAOneLineError) {
    const fs::path dir = tmp("module_missing");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path bin = dir / "snowfx";
    fs::copy_file(SNOWFX_BIN, bin);
    ASSERT_FALSE(fs::exists(dir / "snowfx_commands.so"));

    Result ok = run("flake --radius 20 --size 32 -o " + (dir / "f.png").string(), "", bin.string());
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_TRUE(fs::exists(dir / "f.png"));

    for (const std::string& args : {std::string("schema objects"), std::string("help render"),
                                    "flake --radius 20 --size 32 -o " + (dir / "f.exr").string()}) {
        Result r = run(args, "", bin.string());
        EXPECT_EQ(r.code, 5) << args << ": " << r.err;
        EXPECT_NE(r.err.find((dir / "snowfx_commands.so").string()), std::string::npos) << args << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "f.exr"));
}
