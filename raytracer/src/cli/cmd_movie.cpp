// snowfx movie: a rendered frame sequence to an MP4 through ffmpeg, with the
// OCIO display view applied (movie/movie.h).
#include "cli/support.h"
#include "frames/frames.h"
#include "movie/movie.h"

#include <cstdio>
#include <cstdlib>

namespace snowfx::cli {
namespace {

const char* kUsage =
    R"(usage: snowfx movie PATTERN -o OUT.mp4 [--frames SPEC] [--fps 24] [--view Standard]
                    [--exposure 0] [--crf 18]

Encodes the frames PATTERN names (e.g. 'out/dragon_turntable_####.exr': the
last run of '#' is the zero-padded frame number, as snowfx render writes
them) into an H.264 MP4 with ffmpeg: each frame's beauty R, G, B times
2^exposure through the view of our OCIO config's sRGB display, 8 bits,
BT.709 YCbCr 4:2:0. The movie is written to a temporary file beside OUT and
renamed when ffmpeg has finished, so OUT, if it exists, is complete.

  -o OUT.mp4        the movie (required)
  --frames SPEC     frames in order, e.g. 1-120 (default: every frame of
                    PATTERN on disk, which must then run without gaps)
  --fps F           frames per second (default 24)
  --view V          OCIO view: Standard or "ACES 1.0 SDR" (default Standard)
  --exposure E      stops applied before the view (default 0)
  --crf N           x264 quality, 0 lossless .. 51 (default 18)

Needs ffmpeg on PATH (Debian package ffmpeg; scripts/install-deps.sh).
Exit codes: 0 written, 2 usage, 3 a frame missing or unreadable, 4 OUT not
writable, 5 ffmpeg missing or failed.
)";

double number(ArgReader& r, const std::string& option) {
    const std::string v = r.value(option);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') r.fail(option + " expects a number, got \"" + v + "\"");
    return x;
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("movie", [&] {
        ArgReader r("movie", args);
        movie::MovieSettings s;
        std::string spec;
        while (!r.done()) {
            const std::string a = r.next();
            if (a == "-o" || a == "--output") s.output = r.value(a);
            else if (a == "--frames") spec = r.value(a);
            else if (a == "--fps") {
                s.fps = number(r, a);
                if (!(s.fps > 0 && s.fps <= 1000)) r.fail("--fps expects a number in (0, 1000]");
            } else if (a == "--view") s.view = r.value(a);
            else if (a == "--exposure") s.exposure = number(r, a);
            else if (a == "--crf") s.crf = r.int_value(a, 0, 51);
            else if (!a.empty() && a[0] == '-' && a != "-") r.fail("unknown option " + a);
            else if (s.pattern.empty()) s.pattern = a;
            else r.fail("one frame pattern only (got \"" + s.pattern + "\" and \"" + a + "\")");
        }
        if (s.pattern.empty()) r.fail("missing PATTERN (e.g. 'out/shot_####.exr')");
        if (s.output.empty()) r.fail("missing -o OUT.mp4");
        try {
            if (!spec.empty()) {
                s.frames = parse_frame_spec(spec);
            } else {
                s.frames = movie::find_frames(s.pattern);
                if (s.frames.empty()) throw movie::MovieError(movie::MovieError::Input, s.pattern + ": no frames found");
                std::vector<int> all;
                for (int f = s.frames.front(); f <= s.frames.back(); ++f) all.push_back(f);
                s.frames = all;  // gaps are reported as missing frames
            }
            movie::encode_movie(s, [](int k, int n) {
                std::fprintf(stderr, "\rsnowfx movie: frame %d/%d", k, n);
                if (k == n) std::fprintf(stderr, "\n");
            });
        } catch (const movie::MovieError& e) {
            std::fflush(stdout);
            std::fprintf(stderr, "snowfx movie: error: %s\n", e.what());
            return e.kind == movie::MovieError::Input ? int(kExitInput)
                   : e.kind == movie::MovieError::Output ? int(kExitOutput) : int(kExitRuntime);
        }
        std::printf("wrote %s (%zu frames at %g fps, view %s)\n", s.output.c_str(), s.frames.size(), s.fps,
                    s.view.c_str());
        return int(kExitOk);
    });
}

const CommandRegistrar reg({"movie", "a rendered frame sequence to an MP4 (ffmpeg, OCIO view)", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
