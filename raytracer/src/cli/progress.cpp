#include "cli/progress.h"

#include "cli/support.h"

#include <cstdio>
#include <unistd.h>

namespace snowfx::cli {

ProgressMode parse_progress_mode(const std::string& s) {
    if (s == "bar") return ProgressMode::Bar;
    if (s == "line") return ProgressMode::Line;
    if (s == "alf") return ProgressMode::Alf;
    if (s == "json") return ProgressMode::Json;
    if (s == "none") return ProgressMode::None;
    throw UsageError("--progress expects bar, line, alf, json or none, got \"" + s + "\"");
}

ProgressMode default_progress_mode() { return isatty(STDERR_FILENO) ? ProgressMode::Bar : ProgressMode::Line; }

Progress::Progress(ProgressMode mode, size_t frame_count, std::function<Clock::time_point()> now)
    : mode_(mode), now_(std::move(now)), frames_(frame_count ? frame_count : 1), start_(now_()), last_(start_) {}

void Progress::begin_frame(int frame, size_t index, double resumed) {
    frame_ = frame;
    index_ = index;
    fraction_ = resumed < 0 ? 0 : resumed > 1 ? 1 : resumed;
    not_rendered_ += fraction_ / double(frames_);
    emit(true);
}

void Progress::update(double f) {
    fraction_ = f < 0 ? 0 : f > 1 ? 1 : f;
    emit(false);
}

void Progress::end_frame() {
    fraction_ = 1;
    emit(true);
    if (mode_ == ProgressMode::Bar && bar_drawn_) {
        std::fputc('\n', stderr);
        bar_drawn_ = false;
    }
}

void Progress::wrote(const std::string& path) {
    if (mode_ == ProgressMode::Bar && bar_drawn_) std::fputs("\r\033[K", stderr);
    if (mode_ == ProgressMode::Json) {
        std::string escaped;
        for (char c : path) {
            if (c == '"' || c == '\\') escaped += '\\';
            escaped += c;
        }
        std::printf("{\"event\":\"wrote\",\"path\":\"%s\"}\n", escaped.c_str());
    } else {
        std::printf("wrote %s\n", path.c_str());
    }
    std::fflush(stdout);
}

void Progress::emit(bool force) {
    if (mode_ == ProgressMode::None) return;
    const auto now = now_();
    const double since = std::chrono::duration<double>(now - last_).count();
    // Terminals redraw 4 times a second; a log a person reads gets a record
    // every 10 s; machine formats at most one a second.
    const double interval = mode_ == ProgressMode::Bar ? 0.25 : mode_ == ProgressMode::Line ? 10.0 : 1.0;
    if (!force && since < interval) return;
    const double total = (double(index_) + fraction_) / double(frames_);
    const int alf = int(100 * total);
    if (mode_ == ProgressMode::Alf && alf == last_alf_) return;  // only a new whole percentage
    last_ = now;
    double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rendered = total - not_rendered_;  // by this run: the rate's base
    double eta = rendered > 1e-6 ? elapsed * (1 - total) / rendered : -1;
    char eta_text[32];
    if (eta >= 0) std::snprintf(eta_text, sizeof eta_text, "%.1fs", eta);
    else std::snprintf(eta_text, sizeof eta_text, "?");
    switch (mode_) {
    case ProgressMode::Bar: {
        const int width = 30;
        int filled = int(fraction_ * width + 0.5);
        std::string bar(size_t(filled), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\r\033[Kframe %d (%zu/%zu) [%s] %5.1f%%  elapsed %.1fs  eta %s", frame_, index_ + 1, frames_,
                     bar.c_str(), 100 * fraction_, elapsed, eta_text);
        std::fflush(stderr);
        bar_drawn_ = true;
        break;
    }
    case ProgressMode::Line: {
        std::printf("PROGRESS frame=%d frame_pct=%.1f total_pct=%.1f elapsed=%.1fs eta=%s\n", frame_, 100 * fraction_,
                    100 * total, elapsed, eta_text);
        std::fflush(stdout);
        break;
    }
    case ProgressMode::Alf:
        std::printf("ALF_PROGRESS %d%%\n", alf);
        last_alf_ = alf;
        std::fflush(stdout);
        break;
    case ProgressMode::Json:
        std::printf("{\"event\":\"progress\",\"frame\":%d,\"frame_pct\":%.1f,\"total_pct\":%.1f,\"elapsed\":%.2f,\"eta\":%.2f}\n",
                    frame_, 100 * fraction_, 100 * total, elapsed, eta);
        std::fflush(stdout);
        break;
    case ProgressMode::None: break;
    }
}

}  // namespace snowfx::cli
