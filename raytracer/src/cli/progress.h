// Render progress for people and for farms, one format per run (--progress):
//   bar   a redrawn bar with elapsed time and ETA on stderr (terminals, 4/s);
//   line  readable flushed records on stdout, at each frame's start and end
//         and at most every 10 s between (a log a person can read):
//           PROGRESS frame=12 frame_pct=42.0 total_pct=10.3 elapsed=12.3s eta=17.0s
//   alf   Tractor's (Alfred's) progress lines, when the whole percentage
//         changes, at most once a second:  ALF_PROGRESS 10%
//   json  one JSON object per line on stdout, at most once a second;
//   none  silent.
// The default is `bar` when stderr is a terminal, `line` otherwise.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace snowfx::cli {

enum class ProgressMode { Bar, Line, Alf, Json, None };

// Parses "bar|line|alf|json|none"; throws UsageError.
ProgressMode parse_progress_mode(const std::string& s);
ProgressMode default_progress_mode();

class Progress {
public:
    using Clock = std::chrono::steady_clock;
    // `now`: the clock (tests pass their own).
    Progress(ProgressMode mode, size_t frame_count, std::function<Clock::time_point()> now = Clock::now);
    // `resumed`: the fraction of the frame a checkpoint already holds (it
    // counts as done, but not as work done by this run in the ETA).
    void begin_frame(int frame, size_t index, double resumed = 0);
    void update(double frame_fraction);  // from one thread
    void end_frame();
    // Output lines ("wrote PATH") in the mode's format on stdout.
    void wrote(const std::string& path);
    ProgressMode mode() const { return mode_; }

private:
    void emit(bool force);
    ProgressMode mode_;
    std::function<Clock::time_point()> now_;
    size_t frames_, index_ = 0;
    int frame_ = 0;
    double fraction_ = 0;
    double not_rendered_ = 0;  // of the total: resumed, so excluded from the rate
    Clock::time_point start_, last_;
    bool bar_drawn_ = false;
    int last_alf_ = -1;
};

}  // namespace snowfx::cli
