// Long generator loops stop when asked (issue 27, "Hangs that ignore
// SIGTERM"): snowfall at a high rate, the cover's resampling of a fine
// spacing, and `generate` says why it stopped. Each case is below the
// memory limit (so it really runs) and would run for tens of seconds; a
// SIGTERM after a second must end it within a couple of seconds, exit 143.
#include "harness.h"

using namespace reliability;

namespace {

void expect_prompt_stop(const std::string& what, const std::vector<std::string>& args) {
    SCOPED_TRACE(what);
    double to_exit = -1;
    RunOptions o = within(120);
    o.send_signal = SIGTERM;
    o.signal_after = 1.5;
    o.signal_to_exit = &to_exit;
    const Result r = snowfx(args, o);
    std::printf("[figure] %s: SIGTERM after 1.5 s, exit %d %.2f s later, peak RSS %.0f MiB\n", what.c_str(), r.code,
                to_exit, r.rss_mb);
    EXPECT_EQ(r.code, 143) << r.describe();
    EXPECT_LT(to_exit, SNOWFX_SANITIZED ? 6.0 : 2.5) << "the loop ignored the cancel request";
    EXPECT_TRUE(contains(r.err, "stopped by signal 15")) << r.err;
}

}  // namespace

// Rate mode scans every particle born within the longest lifetime: with
// fall speeds from 0.01 to 20 m/s that is 400 s x 3e5/s = 1.2e8 candidates
// (~20 s), of which only ~4.5e5 are alive (little memory, even unstopped).
TEST(Cancellation, SnowfallAtAHighRateStopsOnSigterm) {
    const std::string dir = scratch("cancel_snowfall");
    const std::string scene = write_scene(dir, R"("generators": [{"generator": "snowfall", "params":
        {"mode": "rate", "rate": 3e5, "fall": "custom", "fall_speed_min": 0.01, "fall_speed_max": 20,
         "flake_count": 1, "radius": 20}}])");
    // The estimate counts every candidate (96 GB): a limit above it lets the scan run.
    expect_prompt_stop("snowfall rate 3e5", {"generate", scene, "--export", dir + "/x.ply", "--memory-limit", "200"});
}

// 4e6 samples on a 2 m plane at the finest spacing: ~10 s of subdivision.
TEST(Cancellation, TheCoverResamplingStopsOnSigterm) {
    const std::string dir = scratch("cancel_cover");
    const std::string scene = write_scene(dir, R"("generators": [{"generator": "cover", "params":
        {"sample_spacing": 1e-9, "max_samples": 4000000, "rays": 1}}])");
    expect_prompt_stop("cover max_samples 4e6", {"generate", scene, "--export", dir + "/x.ply"});
}

TEST(Cancellation, RenderStopsWhileGeneratingToo) {
    const std::string dir = scratch("cancel_render");
    const std::string scene = write_scene(dir, R"("generators": [{"generator": "cover", "params":
        {"sample_spacing": 1e-9, "max_samples": 4000000, "rays": 1}}])");
    expect_prompt_stop("render with cover max_samples 4e6", {"render", scene, "--progress", "none"});
}
