// Frames to a movie: a numbered EXR sequence (the beauty R, G, B of snowfx
// renders) through the OCIO display view into an H.264 MP4 by ffmpeg.
//
//   find_frames      the frame numbers a '#' pattern matches on disk
//   encode_movie     reads, views and pipes every frame to ffmpeg, which
//                    writes a temporary file beside the output; renamed
//                    into place only when ffmpeg succeeded, so an output
//                    that exists is complete.
// Errors are MovieError with the kind of the failure (the command's exit code).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::movie {

struct MovieError : std::runtime_error {
    enum Kind { Input, Output, Tool } kind;
    MovieError(Kind k, const std::string& what) : std::runtime_error(what), kind(k) {}
};

// Frames whose files match `pattern` (its last run of '#' stands for the
// zero-padded frame number, as render outputs are named), sorted. Throws
// MovieError(Input) when the pattern has no '#' or its folder is missing.
std::vector<int> find_frames(const std::string& pattern);

// The frames of `wanted` with no file (all of them exist: empty).
std::vector<int> missing_frames(const std::string& pattern, const std::vector<int>& wanted);

struct MovieSettings {
    std::string pattern;            // input frames, e.g. out/dragon_turntable_####.exr
    std::vector<int> frames;        // in movie order
    std::string output;             // .mp4
    double fps = 24;
    std::string view = "Standard";  // OCIO view of the sRGB display
    double exposure = 0;            // stops, before the view
    int crf = 18;                   // x264 quality (0 lossless .. 51)
    std::string ffmpeg = "ffmpeg";  // program, looked up on PATH
};

// Writes the movie. progress(k, n) after frame k of n. Throws MovieError:
// Input (a frame missing, unreadable, without R/G/B or of another size),
// Tool (ffmpeg missing or failing), Output (the file cannot be written).
void encode_movie(const MovieSettings& s, const std::function<void(int, int)>& progress = {});

}  // namespace snowfx::movie
