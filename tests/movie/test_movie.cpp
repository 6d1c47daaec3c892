// snowfx movie: tiny EXR frames become an MP4 whose frame count, size and
// first-frame colour (the OCIO view of the frame's linear colour) ffprobe /
// ffmpeg read back; missing frames, a missing ffmpeg and an unwritable
// output are one-line errors with their exit codes and leave no file.
#include "color/ocio.h"
#include "frames/frames.h"
#include "movie/movie.h"
#include "stats/exr_image.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace snowfx;

namespace {

struct Output { int code = -1; std::string out; };

Output run(const std::string& cmd) {
    Output r;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

std::string dir_for(const std::string& name) {
    const fs::path d = fs::path(SNOWFX_TEST_TMP) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d.string();
}

// Frame f: a uniform linear colour, different per frame.
glm::vec3 frame_colour(int f) { return {0.18f + 0.05f * float(f), 0.05f, 0.6f}; }

void write_frames(const std::string& pattern, int first, int last, int w, int h) {
    for (int f = first; f <= last; ++f) {
        stats::ExrImage img;
        img.width = w;
        img.height = h;
        img.channel_names = {"R", "G", "B"};
        const glm::vec3 c = frame_colour(f);
        for (int k = 0; k < 3; ++k) img.channels.emplace_back(size_t(w) * size_t(h), c[k]);
        stats::write_exr(img, expand_output_pattern(pattern, f, true));
    }
}

void require_tools() {
    ASSERT_EQ(run("command -v ffmpeg").code, 0) << "ffmpeg is not installed (scripts/install-deps.sh installs it)";
    ASSERT_EQ(run("command -v ffprobe").code, 0) << "ffprobe is not installed (Debian package ffmpeg)";
}

bool only_the_movie_or_nothing(const std::string& dir, const std::string& movie) {
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.find(".tmp") != std::string::npos) return false;  // a temporary file left behind
        if (n.size() > 4 && n.substr(n.size() - 4) == ".mp4" && n != movie) return false;
    }
    return true;
}

}  // namespace

// Odd sizes too: 4:2:0 video needs even ones, the movie pads.
TEST(Movie, FramesBecomeAMovieWithTheirCountSizeAndViewedColour) {
    require_tools();
    for (const glm::ivec2 size : {glm::ivec2(32, 18), glm::ivec2(17, 9)}) {
        const std::string dir = dir_for("movie_ok");
        const std::string pattern = dir + "/shot_####.exr", movie = dir + "/shot.mp4";
        write_frames(pattern, 1, 5, size.x, size.y);
        const Output r = run(std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + movie + " --fps 10");
        ASSERT_EQ(r.code, 0) << r.out;
        ASSERT_TRUE(fs::exists(movie));
        EXPECT_TRUE(only_the_movie_or_nothing(dir, "shot.mp4"));
        const Output probe = run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=nb_read_frames,width,height -of csv=p=0 " + movie);
        ASSERT_EQ(probe.code, 0) << probe.out;
        const int w = (size.x + 1) / 2 * 2, h = (size.y + 1) / 2 * 2;
        EXPECT_EQ(probe.out, std::to_string(w) + "," + std::to_string(h) + ",5\n");
        // The first frame decoded back to 8-bit RGB: the view of frame 1's colour.
        const std::string raw = dir + "/first.rgb";
        ASSERT_EQ(run("ffmpeg -v error -y -i " + movie + " -frames:v 1 -f rawvideo -pix_fmt rgb24 " + raw).code, 0);
        std::ifstream in(raw, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ASSERT_EQ(bytes.size(), size_t(w) * size_t(h) * 3);
        glm::vec3 expect = frame_colour(1);
        color::apply_view(&expect.x, 1, "Standard");
        const size_t centre = (size_t(h / 2) * size_t(w) + size_t(w / 4)) * 3;  // inside the picture, off the pad
        for (int c = 0; c < 3; ++c) {
            const double got = static_cast<unsigned char>(bytes[centre + size_t(c)]);
            // 8-bit quantisation and the limited-range BT.709 YCbCr round trip: a few codes.
            EXPECT_NEAR(got, std::round(std::clamp(expect[c], 0.0f, 1.0f) * 255), 4.0) << "channel " << c;
        }
    }
}

TEST(Movie, MissingFramesAreNamedAndNothingIsWritten) {
    require_tools();
    const std::string dir = dir_for("movie_missing");
    const std::string pattern = dir + "/shot_####.exr", movie = dir + "/shot.mp4";
    write_frames(pattern, 1, 6, 8, 8);
    fs::remove(expand_output_pattern(pattern, 3, true));
    fs::remove(expand_output_pattern(pattern, 4, true));
    Output r = run(std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + movie);
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("missing frames 3-4"), std::string::npos) << r.out;
    r = run(std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + movie + " --frames 1-8");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("3-4,7-8"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(movie));
    EXPECT_TRUE(only_the_movie_or_nothing(dir, "shot.mp4"));
    r = run(std::string(SNOWFX_BIN) + " movie '" + dir + "/none_####.exr' -o " + movie);
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("no frames"), std::string::npos) << r.out;
}

TEST(Movie, MissingFfmpegAndUnwritableOutputAreClearErrors) {
    require_tools();
    const std::string dir = dir_for("movie_errors");
    const std::string pattern = dir + "/shot_####.exr", movie = dir + "/shot.mp4";
    write_frames(pattern, 1, 2, 8, 8);
    // No ffmpeg on PATH.
    Output r = run("env PATH=" + dir + " " + std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + movie);
    EXPECT_EQ(r.code, 5) << r.out;
    EXPECT_NE(r.out.find("ffmpeg not found"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(movie));
    // The output's folder does not exist.
    r = run(std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + dir + "/no/such/folder/shot.mp4");
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
    // A bad view is named.
    r = run(std::string(SNOWFX_BIN) + " movie '" + pattern + "' -o " + movie + " --view Nope");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("Nope"), std::string::npos) << r.out;
    EXPECT_TRUE(only_the_movie_or_nothing(dir, "shot.mp4"));
    EXPECT_FALSE(fs::exists(movie));
}
