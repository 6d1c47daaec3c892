// encode_movie: EXR frames -> OCIO view -> 8-bit RGB piped into ffmpeg
// (libx264, yuv420p with BT.709 matrix and the sRGB transfer tagged, as the
// view encodes) -> temporary file -> rename.
#include "color/ocio.h"
#include "frames/frames.h"
#include "movie/movie.h"
#include "stats/exr_image.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace snowfx::movie {
namespace {

// The program's path on PATH ("" if none): a missing ffmpeg is reported
// before anything is started.
std::string find_program(const std::string& name) {
    if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    std::string d;
    while (std::getline(dirs, d, ':')) {
        const std::string p = (d.empty() ? "." : d) + "/" + name;
        if (access(p.c_str(), X_OK) == 0) return p;
    }
    return "";
}

// A child process whose stdin we write and whose stderr we keep.
class Pipe {
public:
    explicit Pipe(const std::vector<std::string>& argv) {
        int in[2], err[2];
        if (pipe(in) != 0) throw MovieError(MovieError::Tool, std::string("pipe: ") + std::strerror(errno));
        if (pipe(err) != 0) {
            close(in[0]);
            close(in[1]);
            throw MovieError(MovieError::Tool, std::string("pipe: ") + std::strerror(errno));
        }
        pid_ = fork();
        if (pid_ < 0) throw MovieError(MovieError::Tool, std::string("fork: ") + std::strerror(errno));
        if (pid_ == 0) {
            dup2(in[0], 0);
            dup2(err[1], 2);
            close(in[1]);
            close(err[0]);
            std::vector<char*> args;
            for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
            args.push_back(nullptr);
            execv(args[0], args.data());
            _exit(127);
        }
        close(in[0]);
        close(err[1]);
        in_ = in[1];
        err_ = err[0];
    }
    ~Pipe() {
        if (in_ >= 0) close(in_);
        if (pid_ > 0) finish();
        if (err_ >= 0) close(err_);
    }
    // false: the child stopped reading (it failed).
    bool write_all(const uint8_t* data, size_t n) {
        while (n > 0) {
            const ssize_t k = ::write(in_, data, n);
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0) return false;
            data += k;
            n -= size_t(k);
        }
        return true;
    }
    // Closes its stdin, waits; returns its exit code (128 + N after signal N).
    int finish() {
        if (in_ >= 0) close(in_), in_ = -1;
        char buf[4096];
        ssize_t k;
        while ((k = read(err_, buf, sizeof buf)) > 0 || (k < 0 && errno == EINTR))
            if (k > 0) stderr_.append(buf, size_t(k));
        int status = 0;
        while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    const std::string& error_text() const { return stderr_; }

private:
    pid_t pid_ = -1;
    int in_ = -1, err_ = -1;
    std::string stderr_;
};

// SIGPIPE ignored while writing to ffmpeg (a failing ffmpeg is an error we report, not a signal).
struct IgnoreSigpipe {
    struct sigaction old{};
    IgnoreSigpipe() {
        struct sigaction ign{};
        ign.sa_handler = SIG_IGN;
        sigaction(SIGPIPE, &ign, &old);
    }
    ~IgnoreSigpipe() { sigaction(SIGPIPE, &old, nullptr); }
};

const std::vector<float>& colour_channel(const stats::ExrImage& img, const std::string& c) {
    if (const auto* v = img.channel(c)) return *v;
    if (const auto* v = img.channel("beauty." + c)) return *v;
    throw MovieError(MovieError::Input, img.path + ": no " + c + " channel");
}

std::string last_line(const std::string& text) {
    std::string t = text;
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
    const size_t nl = t.find_last_of('\n');
    return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace

void encode_movie(const MovieSettings& s, const std::function<void(int, int)>& progress) {
    namespace fs = std::filesystem;
    if (s.frames.empty()) throw MovieError(MovieError::Input, s.pattern + ": no frames");
    const std::vector<int> missing = missing_frames(s.pattern, s.frames);
    if (!missing.empty())
        throw MovieError(MovieError::Input, s.pattern + ": missing frame" + (missing.size() > 1 ? "s " : " ") +
                                                format_frame_spec(missing) + " (no " +
                                                expand_output_pattern(s.pattern, missing[0], true) + ")");
    if (!(s.fps > 0)) throw MovieError(MovieError::Input, "fps must be > 0");
    if (s.crf < 0 || s.crf > 51) throw MovieError(MovieError::Input, "crf must be in [0, 51]");
    const std::vector<std::string> views = color::views();
    if (std::find(views.begin(), views.end(), s.view) == views.end()) {
        std::string known;
        for (const auto& v : views) known += (known.empty() ? "" : ", ") + v;
        throw MovieError(MovieError::Input, "unknown view \"" + s.view + "\" (the config has: " + known + ")");
    }
    const std::string ffmpeg = find_program(s.ffmpeg);
    if (ffmpeg.empty())
        throw MovieError(MovieError::Tool, s.ffmpeg + " not found on PATH: install the Debian package ffmpeg "
                                                      "(scripts/install-deps.sh does)");
    const fs::path out(s.output);
    const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw MovieError(MovieError::Output, s.output + ": folder " + dir.string() + " does not exist");
    const fs::path tmp = dir / ("." + out.stem().string() + ".tmp" + std::to_string(getpid()) + ".mp4");

    stats::ExrImage first;
    try {
        first = stats::read_exr(expand_output_pattern(s.pattern, s.frames[0], true));
    } catch (const stats::ImageError& e) {
        throw MovieError(MovieError::Input, e.what());
    }
    const int w = first.width, h = first.height;
    std::ostringstream size, rate;
    size << w << "x" << h;
    rate.precision(12);
    rate << s.fps;
    const std::vector<std::string> argv = {
        ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
        "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size.str(), "-framerate", rate.str(), "-i", "-",
        // Even size for 4:2:0; the view's sRGB-encoded values into BT.709 YCbCr.
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv,format=yuv420p",
        "-c:v", "libx264", "-preset", "medium", "-crf", std::to_string(s.crf),
        "-colorspace", "bt709", "-color_primaries", "bt709", "-color_trc", "iec61966-2-1", "-color_range", "tv",
        "-movflags", "+faststart", "-f", "mp4", tmp.string()};
    IgnoreSigpipe guard;
    auto fail_tool = [&](Pipe& p, const std::string& what) {
        const int code = p.finish();
        fs::remove(tmp, ec);
        const std::string why = last_line(p.error_text());
        throw MovieError(MovieError::Tool, what + " (ffmpeg exit code " + std::to_string(code) + (why.empty() ? "" : ": " + why) + ")");
    };
    std::vector<uint8_t> px(size_t(w) * size_t(h) * 3);
    std::vector<float> rgb(px.size());
    const float k = float(std::exp2(s.exposure));
    {
        Pipe p(argv);
        for (size_t i = 0; i < s.frames.size(); ++i) {
            const std::string file = expand_output_pattern(s.pattern, s.frames[i], true);
            stats::ExrImage img;
            try {
                img = i == 0 ? std::move(first) : stats::read_exr(file);
            } catch (const stats::ImageError& e) {
                p.finish();
                fs::remove(tmp, ec);
                throw MovieError(MovieError::Input, e.what());
            }
            if (img.width != w || img.height != h) {
                p.finish();
                fs::remove(tmp, ec);
                throw MovieError(MovieError::Input, file + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                                        ", the first frame is " + size.str());
            }
            const std::vector<float>* c[3];
            try {
                c[0] = &colour_channel(img, "R"), c[1] = &colour_channel(img, "G"), c[2] = &colour_channel(img, "B");
            } catch (const MovieError&) {
                p.finish();
                fs::remove(tmp, ec);
                throw;
            }
            for (size_t j = 0; j < img.pixel_count(); ++j)
                for (int ch = 0; ch < 3; ++ch) {
                    const float v = (*c[ch])[j];
                    rgb[3 * j + size_t(ch)] = std::isfinite(v) ? v * k : 0.0f;
                }
            color::apply_view(rgb.data(), img.pixel_count(), s.view);
            for (size_t j = 0; j < rgb.size(); ++j) px[j] = uint8_t(std::lround(std::clamp(rgb[j], 0.0f, 1.0f) * 255.0f));
            if (!p.write_all(px.data(), px.size())) fail_tool(p, "ffmpeg stopped reading at frame " + std::to_string(s.frames[i]));
            if (progress) progress(int(i + 1), int(s.frames.size()));
        }
        const int code = p.finish();
        if (code != 0) {
            fs::remove(tmp, ec);
            const std::string why = last_line(p.error_text());
            throw MovieError(MovieError::Tool, "ffmpeg failed with exit code " + std::to_string(code) + (why.empty() ? "" : ": " + why));
        }
    }
    fs::rename(tmp, out, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw MovieError(MovieError::Output, s.output + ": cannot rename the temporary file: " + ec.message());
    }
}

}  // namespace snowfx::movie
