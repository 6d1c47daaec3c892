// Checkpoint/resume of a long frame (docs/farm.md): an interrupted frame,
// resumed, is bit-identical to an uninterrupted render. First through the
// renderer's API (cancel after K tiles, periodic snapshots), then through the
// snowfx command as a farm drives it (SIGTERM, SIGKILL with --checkpoint,
// checkpoints of another render ignored, the final name never incomplete).
#include "render/api.h"
#include "render/render_fixture.h"
#include "stats/exr_image.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace snowfx;

namespace {

// ---------------------------------------------------------------- API level

test::TestScene small_scene() {
    test::TestScene t(96, 64);  // 6 x 4 tiles
    t.scene.camera.position = {0, 1.5, 3};
    t.scene.camera.look_at = {0, 0.3, 0};
    t.scene.render.max_depth = 6;
    t.material("ground", "diffuse").set("color", test::constant_texture(glm::dvec3(0.6)));
    t.light("sky").set("radiance", glm::dvec3(1.0));
    t.mesh(test::quad(3), "ground", glm::mat4(1), 1);
    t.mesh(test::uv_sphere(0.5f, 24), "ground", glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)), 2);
    return t;
}

render::FrameJob job_of(const test::TestScene& t, int spp, int threads) {
    render::FrameJob job;
    job.scene = &t.scene;
    job.geometry = &t.geometry;
    job.camera = t.scene.camera;
    job.spp = spp;
    job.seed = 9;
    job.threads = threads;
    return job;
}

size_t done_count(const render::Film& f) {
    const auto& ck = f.layers.at("checkpoint");
    size_t n = 0;
    for (size_t p = 0; p < ck.data.size() / 2; ++p) n += ck.data[2 * p] == 1.0f;
    return n;
}

// Every film layer bit for bit (memcmp: +0/-0 and NaN patterns count).
void expect_same_pixels(const render::Film& a, const render::Film& b, const std::string& what) {
    for (const char* name : {"beauty", "variance", "spp", "albedo", "normal", "depth", "object_id"}) {
        const auto& x = a.layers.at(name).data;
        const auto& y = b.layers.at(name).data;
        ASSERT_EQ(x.size(), y.size()) << what << " " << name;
        EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0) << what << ": layer " << name << " differs";
    }
}

}  // namespace

// Cancel after 5 of 24 tiles on 2 threads, resume on 1 thread: same film.
TEST(ResumeApi, CancelledFrameResumesBitIdentical) {
    const test::TestScene t = small_scene();
    render::FrameJob full_job = job_of(t, 8, 2);
    const render::Film full = render::render_frame(full_job);

    std::atomic<bool> cancel{false};
    int calls = 0;
    render::FrameJob cut = job_of(t, 8, 2);
    cut.cancel = &cancel;
    cut.progress = [&](double) {
        if (++calls == 5) cancel = true;
    };
    const render::Film partial = render::render_frame(cut);
    ASSERT_TRUE(partial.partial);
    ASSERT_EQ(partial.layers.count("checkpoint"), 1u);
    const size_t done = done_count(partial);
    EXPECT_GE(done, 5u * 16 * 16);        // the tiles that reported, at least
    EXPECT_LT(done, size_t(96 * 64));     // not everything
    EXPECT_EQ(partial.metadata.at("snowfx:partial"), "1");

    render::FrameJob resume = job_of(t, 8, 1);
    resume.resume = &partial;
    double first_progress = -1;
    resume.progress = [&](double f) {
        if (first_progress < 0) first_progress = f;
    };
    const render::Film resumed = render::render_frame(resume);
    EXPECT_FALSE(resumed.partial);
    expect_same_pixels(resumed, full, "resumed");
    EXPECT_EQ(resumed.nan_samples, full.nan_samples);
    EXPECT_EQ(resumed.inf_samples, full.inf_samples);
    EXPECT_EQ(resumed.metadata.at("snowfx:resumed_pixels"), std::to_string(done));
    EXPECT_LT(std::stoull(resumed.metadata.at("snowfx:rays")), std::stoull(full.metadata.at("snowfx:rays")));
    // Progress starts at the resumed fraction, not at 0.
    EXPECT_NEAR(first_progress, double(done) / (96 * 64), 1e-9);
}

// Periodic snapshots while the render runs: each holds only completed pixels,
// exactly as the final film has them, never fewer than the previous one; and
// a frame resumed from the middle one is bit-identical.
TEST(ResumeApi, PeriodicSnapshotsHoldOnlyCompletedPixels) {
    const test::TestScene t = small_scene();
    // 256 spp on one thread: ~1 s on an idle machine, room for many 0.02 s
    // snapshots (48 spp on 2 threads finished in 0.1 s, too fast for two).
    const render::Film full = render::render_frame(job_of(t, 256, 2));
    std::vector<render::Film> snaps;
    std::mutex m;
    render::FrameJob job = job_of(t, 256, 1);
    job.checkpoint_seconds = 0.02;
    job.checkpoint = [&](const render::Film& s) {
        std::lock_guard<std::mutex> lock(m);
        snaps.push_back(s);
    };
    const render::Film again = render::render_frame(job);
    expect_same_pixels(again, full, "with checkpoints");
    ASSERT_GE(snaps.size(), 2u) << "the render was too fast to take two snapshots: " << full.seconds << " s";
    size_t previous = 0;
    const auto& fb = full.layers.at("beauty").data;
    const auto& fs_ = full.layers.at("spp").data;
    for (const render::Film& s : snaps) {
        EXPECT_TRUE(s.partial);
        const size_t done = done_count(s);
        EXPECT_GT(done, previous);  // only snapshots with new pixels are passed on
        previous = done;
        const auto& ck = s.layers.at("checkpoint").data;
        const auto& sb = s.layers.at("beauty").data;
        const auto& ss = s.layers.at("spp").data;
        size_t wrong = 0;
        for (size_t p = 0; p < ck.size() / 2; ++p) {
            const bool d = ck[2 * p] == 1.0f;
            for (int c = 0; c < 3; ++c) wrong += d ? std::memcmp(&sb[3 * p + c], &fb[3 * p + c], 4) != 0 : sb[3 * p + c] != 0;
            wrong += d ? ss[p] != fs_[p] : ss[p] != 0;
        }
        EXPECT_EQ(wrong, 0u) << "snapshot with " << done << " done pixels";
    }
    const render::Film& middle = snaps[snaps.size() / 2];
    render::FrameJob resume = job_of(t, 256, 2);
    resume.resume = &middle;
    expect_same_pixels(render::render_frame(resume), full, "resumed from a snapshot");
}

// A resume film of the wrong size or without its checkpoint layer is refused.
TEST(ResumeApi, MalformedResumeFilmThrows) {
    const test::TestScene t = small_scene();
    render::Film plain = render::render_frame(job_of(t, 1, 1));  // complete: no checkpoint layer
    render::FrameJob job = job_of(t, 1, 1);
    job.resume = &plain;
    EXPECT_THROW(render::render_frame(job), std::runtime_error);
    test::TestScene other = small_scene();
    other.scene.render.width = 48;
    std::atomic<bool> cancel{true};
    render::FrameJob cut = job_of(other, 1, 1);
    cut.cancel = &cancel;
    const render::Film small = render::render_frame(cut);
    job.resume = &small;
    EXPECT_THROW(render::render_frame(job), std::runtime_error);
}

// ---------------------------------------------------------------- the command

namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Each test's own folder (ctest runs them in parallel processes).
std::string g_dir;
std::string tmp(const std::string& name) { return g_dir + "/" + name; }

// The render every command test compares with: 320x180 at 256 spp of the
// minimal scene on one thread takes ~4 s on an idle machine (more under
// ctest -j2): long enough to be interrupted after its first progress record
// or its first 1 s checkpoint. The result does not depend on the thread count.
const char* kScene = SNOWFX_TEST_DATA "/scenes/good_minimal.json";
const std::vector<std::string> kArgs = {"-D", "render/width=320", "-D", "render/height=180", "--spp", "256",
                                        "--threads", "1"};

struct Child {
    pid_t pid = -1;
    std::string out, err;
};

Child start(const std::string& name, std::vector<std::string> extra) {
    Child c;
    c.out = tmp(name + ".out");
    c.err = tmp(name + ".err");
    std::vector<std::string> args = {SNOWFX_BIN, "render", kScene, "--progress", "line"};
    args.insert(args.end(), kArgs.begin(), kArgs.end());
    args.insert(args.end(), extra.begin(), extra.end());
    c.pid = fork();
    if (c.pid == 0) {
        if (!freopen(c.out.c_str(), "w", stdout) || !freopen(c.err.c_str(), "w", stderr)) _exit(126);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return c;
}

// Exit code, or 128+signal when killed.
int finish(const Child& c) {
    int status = 0;
    waitpid(c.pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::string& name, std::vector<std::string> extra) { return finish(start(name, std::move(extra))); }

// Waits (up to 60 s) until `ready` holds; false on timeout.
bool wait_for(const std::function<bool()>& ready) {
    const auto t0 = std::chrono::steady_clock::now();
    while (!ready()) {
        if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60)) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

// Every channel bit for bit.
void expect_same_exr(const std::string& a, const std::string& b) {
    const stats::ExrImage x = stats::read_exr(a), y = stats::read_exr(b);
    ASSERT_EQ(x.channel_names, y.channel_names);
    for (size_t c = 0; c < x.channels.size(); ++c)
        EXPECT_EQ(std::memcmp(x.channels[c].data(), y.channels[c].data(), x.channels[c].size() * sizeof(float)), 0)
            << a << " vs " << b << ": channel " << x.channel_names[c] << " differs";
}

size_t file_done_pixels(const std::string& path) {
    const stats::ExrImage img = stats::read_exr(path);
    const auto* d = img.channel("checkpoint.done");
    if (!d) return 0;
    size_t n = 0;
    for (float v : *d) n += v == 1.0f;
    return n;
}

class ResumeCommand : public ::testing::Test {
protected:
    void SetUp() override {
        g_dir = std::string(SNOWFX_TEST_TMP) + "/resume/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(g_dir);
        fs::create_directories(g_dir);
    }
    // The uninterrupted render to compare with.
    static std::string reference() {
        const std::string path = tmp("reference_1.exr");
        if (!fs::exists(path)) {
            EXPECT_EQ(run("reference", {"-o", tmp("reference_#.exr")}), 0) << slurp(tmp("reference.err"));
        }
        return path;
    }
};

}  // namespace

// SIGTERM mid-frame, then --resume: the frame equals the uninterrupted one,
// the progress records start at the resumed fraction, the checkpoint is gone.
TEST_F(ResumeCommand, SigtermThenResumeIsBitIdentical) {
    const std::string exr = tmp("term_1.exr"), partial = tmp("term_1.partial.exr");
    // JSON records come every second (`line` only every 10 s, after this frame ends).
    Child c = start("term", {"-o", tmp("term_#.exr"), "--progress", "json"});
    ASSERT_TRUE(wait_for([&] {
        const std::string o = slurp(c.out);
        return o.find("\"event\":\"progress\"") != std::string::npos &&
               o.find("\"frame_pct\":0.0,") != o.rfind("\"frame_pct\":");  // a record past 0 %
    })) << slurp(c.err);
    kill(c.pid, SIGTERM);
    ASSERT_EQ(finish(c), 128 + SIGTERM) << slurp(c.err);
    ASSERT_FALSE(fs::exists(exr));
    ASSERT_TRUE(fs::exists(partial));
    const size_t done = file_done_pixels(partial);
    ASSERT_GT(done, 0u);
    ASSERT_LT(done, 320u * 180) << "the render finished before SIGTERM";

    ASSERT_EQ(run("term2", {"-o", tmp("term_#.exr"), "--resume"}), 0) << slurp(tmp("term2.err"));
    expect_same_exr(exr, reference());
    EXPECT_FALSE(fs::exists(partial));
    EXPECT_NE(slurp(tmp("term2.err")).find("resuming from " + partial), std::string::npos) << slurp(tmp("term2.err"));
    const stats::ExrImage img = stats::read_exr(exr);
    EXPECT_EQ(img.attributes.at("snowfx:resumed_pixels"), std::to_string(done));
    // The first record after "frame_pct=0.0" says how much was resumed.
    const std::string o = slurp(tmp("term2.out"));
    const size_t first = o.find("PROGRESS frame=1 frame_pct=");
    ASSERT_NE(first, std::string::npos) << o;
    const double pct = std::stod(o.substr(first + std::strlen("PROGRESS frame=1 frame_pct=")));
    EXPECT_NEAR(pct, 100.0 * done / (320 * 180), 0.06) << o;
}

// SIGKILL (no handler runs) after a checkpoint: the frame resumes from it,
// renders fewer rays than a full frame and equals the reference. While the
// render runs, the final name never exists.
TEST_F(ResumeCommand, SigkillAfterCheckpointResumes) {
    const std::string exr = tmp("kill_1.exr"), partial = tmp("kill_1.partial.exr");
    Child c = start("kill", {"-o", tmp("kill_#.exr"), "--checkpoint", "1"});
    bool final_seen = false;
    ASSERT_TRUE(wait_for([&] {
        final_seen = final_seen || fs::exists(exr);
        return fs::exists(partial);
    })) << slurp(c.err);
    kill(c.pid, SIGKILL);
    ASSERT_EQ(finish(c), 128 + SIGKILL);
    EXPECT_FALSE(final_seen);
    EXPECT_FALSE(fs::exists(exr));
    const size_t done = file_done_pixels(partial);  // a complete, readable file
    ASSERT_GT(done, 0u);
    ASSERT_LT(done, 320u * 180) << "the render finished before SIGKILL";

    ASSERT_EQ(run("kill2", {"-o", tmp("kill_#.exr"), "--resume", "--checkpoint", "1"}), 0) << slurp(tmp("kill2.err"));
    expect_same_exr(exr, reference());
    EXPECT_FALSE(fs::exists(partial));
    const stats::ExrImage resumed = stats::read_exr(exr), full = stats::read_exr(reference());
    EXPECT_EQ(resumed.attributes.at("snowfx:resumed_pixels"), std::to_string(done));
    EXPECT_EQ(full.attributes.at("snowfx:resumed_pixels"), "0");
    EXPECT_LT(std::stoull(resumed.attributes.at("snowfx:rays")), std::stoull(full.attributes.at("snowfx:rays")));
    for (auto& e : fs::directory_iterator(tmp(""))) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// A checkpoint of another render (seed, spp or scene differ) is ignored with
// one warning naming the file and the key; the frame is rendered afresh.
TEST_F(ResumeCommand, CheckpointOfAnotherRenderIsIgnored) {
    // A genuine checkpoint of the reference render, kept aside.
    const std::string kept = tmp("kept.partial.exr");
    Child c = start("other", {"-o", tmp("other_#.exr"), "--checkpoint", "1"});
    ASSERT_TRUE(wait_for([&] { return fs::exists(tmp("other_1.partial.exr")); })) << slurp(c.err);
    kill(c.pid, SIGTERM);
    ASSERT_EQ(finish(c), 128 + SIGTERM) << slurp(c.err);
    fs::copy_file(tmp("other_1.partial.exr"), kept, fs::copy_options::overwrite_existing);
    ASSERT_GT(file_done_pixels(kept), 0u);

    struct Case { std::vector<std::string> args; std::string key; };
    const Case cases[] = {{{"--seed", "3"}, "snowfx:seed is 0 in the file, 3 in this render"},
                          {{"--spp", "2"}, "snowfx:spp is 256 in the file, 2 in this render"},
                          {{"-D", "/camera/fov=41"}, "snowfx:scene_hash is "}};
    int n = 0;
    for (const Case& k : cases) {
        const std::string name = "mismatch" + std::to_string(++n);
        const std::string pattern = tmp(name + "_#.exr"), partial = tmp(name + "_1.partial.exr");
        fs::copy_file(kept, partial);
        std::vector<std::string> args = {"-o", pattern, "--resume"};
        args.insert(args.end(), k.args.begin(), k.args.end());
        ASSERT_EQ(run(name, args), 0) << slurp(tmp(name + ".err"));
        const std::string err = slurp(tmp(name + ".err"));
        const std::string warning = "snowfx render: warning: " + partial + ": checkpoint ignored: " + k.key;
        EXPECT_NE(err.find(warning), std::string::npos) << err;
        EXPECT_EQ(err.find("resuming"), std::string::npos) << err;
        const stats::ExrImage img = stats::read_exr(tmp(name + "_1.exr"));
        EXPECT_EQ(img.attributes.at("snowfx:resumed_pixels"), "0");
        EXPECT_FALSE(fs::exists(partial));
        if (n == 1) {  // rendered afresh: equal to a fresh render with that seed
            ASSERT_EQ(run("fresh3", {"-o", tmp("fresh3_#.exr"), "--seed", "3"}), 0);
            expect_same_exr(tmp(name + "_1.exr"), tmp("fresh3_1.exr"));
        }
    }
}
