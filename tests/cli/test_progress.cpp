// Progress records at the cadence each format promises, on a clock the test
// drives: `line` a person can read (frame start, end, every 10 s), `alf`
// only on a new whole percentage, never both formats in one run.
#include "cli/progress.h"
#include "cli/support.h"

#include <gtest/gtest.h>

#include <string>

using namespace snowfx::cli;

namespace {

struct FakeClock {
    Progress::Clock::time_point t{};
    void advance(double s) { t += std::chrono::duration_cast<Progress::Clock::duration>(std::chrono::duration<double>(s)); }
};

size_t count(const std::string& s, const std::string& what) {
    size_t n = 0;
    for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

// One frame of 60 s with an update every 50 ms (what the render loop does).
std::string one_minute_frame(ProgressMode mode) {
    FakeClock c;
    testing::internal::CaptureStdout();
    {
        Progress p(mode, 1, [&c] { return c.t; });
        p.begin_frame(1, 0);
        for (int i = 1; i <= 1200; ++i) {
            c.advance(0.05);
            p.update(i / 1200.0);
        }
        p.end_frame();
    }
    return testing::internal::GetCapturedStdout();
}

}  // namespace

TEST(Progress, LineRecordsAtFrameStartEndAndEveryTenSeconds) {
    const std::string out = one_minute_frame(ProgressMode::Line);
    // Start, 10 s ... 60 s (the last update), end: 8 records, not 60.
    EXPECT_EQ(count(out, "PROGRESS frame=1 "), 8u) << out;
    EXPECT_EQ(count(out, "ALF_PROGRESS"), 0u) << out;
    EXPECT_NE(out.find("PROGRESS frame=1 frame_pct=0.0 total_pct=0.0 elapsed=0.0s"), std::string::npos) << out;
    EXPECT_NE(out.find("frame_pct=100.0 total_pct=100.0 elapsed=60.0s eta=0.0s"), std::string::npos) << out;
}

TEST(Progress, AlfOnEachNewWholePercentAtMostOnceASecond) {
    const std::string out = one_minute_frame(ProgressMode::Alf);
    EXPECT_EQ(count(out, "PROGRESS frame="), 0u) << out;
    // 0 % at the start, then one line a second (the percentage grows 1.67 %/s): 0, 1, 3, 5 ... 100.
    const size_t n = count(out, "ALF_PROGRESS ");
    EXPECT_GE(n, 60u) << out;
    EXPECT_LE(n, 62u) << out;
    EXPECT_NE(out.find("ALF_PROGRESS 0%\n"), std::string::npos) << out;
    EXPECT_NE(out.find("ALF_PROGRESS 100%\n"), std::string::npos) << out;
}

TEST(Progress, AlfRepeatsNoPercentage) {
    // A slow frame: 10 minutes, so many seconds share a percentage.
    FakeClock c;
    testing::internal::CaptureStdout();
    {
        Progress p(ProgressMode::Alf, 1, [&c] { return c.t; });
        p.begin_frame(1, 0);
        for (int i = 1; i <= 6000; ++i) {
            c.advance(0.1);
            p.update(i / 6000.0);
        }
        p.end_frame();
    }
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_EQ(count(out, "ALF_PROGRESS "), 101u) << out;
}

TEST(Progress, ModesParseAndBadOnesAreUsageErrors) {
    EXPECT_EQ(parse_progress_mode("alf"), ProgressMode::Alf);
    EXPECT_EQ(parse_progress_mode("line"), ProgressMode::Line);
    EXPECT_THROW(parse_progress_mode("loud"), UsageError);
}
