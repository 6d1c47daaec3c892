// Slurm job arrays: the chunk plan, the generated script run by bash for each
// array task (with a stand-in snowfx that records its arguments), and the
// scontrol parser on output captured from a real slurmctld 22.05.
#include "farm/process.h"
#include "farm/sbatch_script.h"
#include "farm/slurm_status.h"
#include "frames/frames.h"

#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace snowfx;
using namespace snowfx::farm;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << "missing test input " << path;
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs `script` as array task `task_id` (Slurm's variables set as sbatch
// would) with a stand-in snowfx that prints its arguments one per line.
std::vector<std::string> run_task(const ArrayPlan& plan, JobOptions o, int task_id) {
    // One folder per test: ctest runs the tests of this file in parallel
    // (a shared one let one test's script run the other's).
    const fs::path dir = fs::path(SNOWFX_TEST_TMP) / "fake" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir);
    const std::string fake = (dir / "snowfx").string();
    {
        std::ofstream f(fake);
        f << "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done\n";
    }
    fs::permissions(fake, fs::perms::owner_all);
    o.snowfx = fake;
    const std::string script = (dir / "job.sbatch").string();
    std::ofstream(script) << sbatch_script(plan, o);
    std::vector<std::string> env_args = {"env", "SLURM_ARRAY_TASK_ID=" + std::to_string(task_id),
                                         "SLURM_ARRAY_JOB_ID=77"};
    if (plan.contiguous) env_args.push_back("SLURM_ARRAY_TASK_STEP=" + std::to_string(plan.chunk * plan.frame_step));
    env_args.push_back("bash");
    env_args.push_back(script);
    ProcessResult r = run_process(env_args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> args;
    std::istringstream in(r.out);
    for (std::string l; std::getline(in, l);) args.push_back(l);
    return args;
}

std::string frames_arg(const std::vector<std::string>& args) {
    for (size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == "--frames") return args[i + 1];
    return "";
}

}  // namespace

TEST(ArrayPlan, ContiguousRangeUsesTaskIdAsFirstFrame) {
    ArrayPlan p = plan_array(parse_frame_spec("1-120"), 10);
    EXPECT_TRUE(p.contiguous);
    EXPECT_EQ(p.array, "1-120:10");
    ASSERT_EQ(p.task_ids.size(), 12u);
    EXPECT_EQ(p.task_ids[11], 111);
    EXPECT_EQ(p.chunk_specs[0], "1-10");
    EXPECT_EQ(p.chunk_specs[11], "111-120");
}

TEST(ArrayPlan, RangeNotDivisibleByChunkEndsShort) {
    // OpenCue once computed a wrong last chunk here.
    ArrayPlan p = plan_array(parse_frame_spec("1-12"), 5);
    EXPECT_EQ(p.array, "1-12:5");
    ASSERT_EQ(p.chunk_specs.size(), 3u);
    EXPECT_EQ(p.chunk_specs[2], "11-12");
}

TEST(ArrayPlan, SteppedRange) {
    ArrayPlan p = plan_array(parse_frame_spec("1-20x2"), 3);
    EXPECT_EQ(p.array, "1-19:6");
    EXPECT_EQ(p.chunk_specs[0], "1-5x2");
    EXPECT_EQ(p.chunk_specs.back(), "19");
}

TEST(ArrayPlan, ListsAndOutOfRangeIdsUseAChunkTable) {
    ArrayPlan p = plan_array(parse_frame_spec("1-10x2,20-30"), 4);
    EXPECT_FALSE(p.contiguous);
    EXPECT_EQ(p.array, "0-3");
    EXPECT_EQ(p.chunk_specs[0], "1-7x2");
    EXPECT_EQ(p.chunk_specs[1], "9,20-22");
    EXPECT_EQ(p.chunk_specs[3], "27-30");
    EXPECT_FALSE(plan_array(parse_frame_spec("1001-1100"), 10).contiguous);  // past MaxArraySize
    EXPECT_FALSE(plan_array(parse_frame_spec("-5-5"), 10).contiguous);       // negative frames
    EXPECT_THROW(plan_array({}, 10), std::invalid_argument);
    EXPECT_THROW(plan_array({1}, 0), std::invalid_argument);
}

TEST(ArrayPlan, EveryFrameInExactlyOneChunk) {
    for (const char* spec : {"1-120", "1-12", "1-20x2", "1-10x2,20-30", "1001-1100", "-5-5", "7"}) {
        for (int chunk : {1, 3, 10}) {
            const auto frames = parse_frame_spec(spec);
            ArrayPlan p = plan_array(frames, chunk);
            std::vector<int> all;
            for (const auto& c : p.chunk_specs) {
                auto part = parse_frame_spec(c);
                EXPECT_LE(part.size(), size_t(chunk)) << spec << " " << c;
                all.insert(all.end(), part.begin(), part.end());
            }
            EXPECT_EQ(all, frames) << spec << " chunk " << chunk;
        }
    }
}

TEST(SbatchScript, EachContiguousTaskRendersItsChunk) {
    ArrayPlan p = plan_array(parse_frame_spec("1-12"), 5);
    JobOptions o;
    o.scene = "/scenes/turn table.json";  // a blank survives quoting
    o.render_args = {"-o", "out/frame_####.exr", "--spp", "4"};
    o.frames_description = "1-12";
    const std::string s = sbatch_script(p, o);
    EXPECT_NE(s.find("#SBATCH --array=1-12:5\n"), std::string::npos) << s;
    for (size_t i = 0; i < p.task_ids.size(); ++i) {
        auto args = run_task(p, o, p.task_ids[i]);
        ASSERT_GE(args.size(), 4u);
        EXPECT_EQ(args[0], "render");
        EXPECT_EQ(args[1], "/scenes/turn table.json");
        EXPECT_EQ(parse_frame_spec(frames_arg(args)), parse_frame_spec(p.chunk_specs[i])) << frames_arg(args);
        EXPECT_NE(std::find(args.begin(), args.end(), "--skip-existing"), args.end());
        // A killed or requeued task continues its frame from the checkpoint.
        EXPECT_NE(std::find(args.begin(), args.end(), "--resume"), args.end());
        auto ck = std::find(args.begin(), args.end(), "--checkpoint");
        ASSERT_NE(ck, args.end());
        ASSERT_NE(ck + 1, args.end());
        EXPECT_EQ(*(ck + 1), "60");
        EXPECT_EQ(args[args.size() - 3], "out/frame_####.exr");
    }
    o.checkpoint_seconds = 0;  // only the SIGTERM flush: no periodic checkpoints
    auto args = run_task(p, o, p.task_ids[0]);
    EXPECT_EQ(std::find(args.begin(), args.end(), "--checkpoint"), args.end());
    EXPECT_NE(std::find(args.begin(), args.end(), "--resume"), args.end());
}

TEST(SbatchScript, SteppedAndTableTasksRenderTheirChunks) {
    for (const char* spec : {"1-20x2", "1-10x2,20-30", "-3-4"}) {
        ArrayPlan p = plan_array(parse_frame_spec(spec), 3);
        JobOptions o;
        o.scene = "s.json";
        for (size_t i = 0; i < p.task_ids.size(); ++i) {
            auto args = run_task(p, o, p.task_ids[i]);
            EXPECT_EQ(parse_frame_spec(frames_arg(args)), parse_frame_spec(p.chunk_specs[i])) << spec;
        }
    }
}

TEST(SbatchScript, DirectivesForPartitionLogsAndLimits) {
    ArrayPlan p = plan_array(parse_frame_spec("1-4"), 2);
    JobOptions o;
    o.job_name = "snowfx-shot";
    o.partition = "render";
    o.log_dir = "/logs";
    o.cpus_per_task = 8;
    o.time_limit = "02:00:00";
    o.workdir = "/show";
    const std::string s = sbatch_script(p, o);
    for (const char* d : {"#SBATCH --partition=render\n", "#SBATCH --output=/logs/snowfx-shot-%A_%a.log\n",
                          "#SBATCH --cpus-per-task=8\n", "#SBATCH --time=02:00:00\n", "#SBATCH --chdir=/show\n",
                          "#SBATCH --comment=snowfx-array=1-4:2\n", "#SBATCH --job-name=snowfx-shot\n"})
        EXPECT_NE(s.find(d), std::string::npos) << d;
    EXPECT_EQ(s.find("--partition"), s.find("#SBATCH --partition") + 8);
}

TEST(ShellQuote, SurvivesQuotesAndBlanks) {
    EXPECT_EQ(shell_quote("a b"), "'a b'");
    EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
    ProcessResult r = run_process({"bash", "-c", "printf %s " + shell_quote("x'y \"$HOME\" z")});
    EXPECT_EQ(r.out, "x'y \"$HOME\" z");
}

// A control character (a newline in a scene's path) stays on its script line.
TEST(ShellQuote, ControlCharactersStayOnOneLine) {
    const std::string nasty = "shot\nrm -rf ~ 'x' \\ \t\x01.json";
    const std::string q = shell_quote(nasty);
    EXPECT_EQ(q.find('\n'), std::string::npos) << q;
    ProcessResult r = run_process({"bash", "-c", "printf %s " + q});
    EXPECT_EQ(r.out, nasty);
}

TEST(SlurmStatus, ArrayIndexSyntax) {
    EXPECT_EQ(parse_array_indices("1,4,7,10"), (std::vector<int>{1, 4, 7, 10}));
    EXPECT_EQ(parse_array_indices("4-10:3"), (std::vector<int>{4, 7, 10}));
    EXPECT_EQ(parse_array_indices("0-3%2"), (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(parse_array_indices("1-2,5"), (std::vector<int>{1, 2, 5}));
    EXPECT_THROW(parse_array_indices("x"), std::invalid_argument);
}

// Captured from slurmctld 22.05 (scripts/slurm-test.sh's cluster): a 4-task
// array 1-10:3 before any task started: one record for all pending tasks.
TEST(SlurmStatus, PendingArrayFromRealScontrol) {
    auto recs = parse_scontrol(read_text(std::string(SNOWFX_TEST_DATA) + "/scontrol_array_pending.txt"));
    ASSERT_EQ(recs.size(), 1u);
    JobStatus js = summarise("1", recs);
    ASSERT_EQ(js.tasks.size(), 4u);
    EXPECT_EQ(js.counts["PENDING"], 4);
    EXPECT_FALSE(js.finished());
    EXPECT_FALSE(js.any_failed());
}

// The same job after task 4 was cancelled while pending, task 7 exited 3 and
// the others completed.
TEST(SlurmStatus, FinishedArrayFromRealScontrol) {
    const std::string text = read_text(std::string(SNOWFX_TEST_DATA) + "/scontrol_array_done.txt");
    auto recs = parse_scontrol(text);
    ASSERT_EQ(recs.size(), 3u);
    JobStatus js = summarise("1", recs);
    ASSERT_EQ(js.tasks.size(), 3u);
    EXPECT_TRUE(js.finished());
    EXPECT_TRUE(js.any_failed());
    EXPECT_EQ(js.tasks[0].task, 1);
    EXPECT_EQ(js.tasks[0].state, "COMPLETED");
    EXPECT_EQ(js.tasks[0].node, "snowfx-node");
    EXPECT_EQ(js.tasks[1].task, 7);
    EXPECT_EQ(js.tasks[1].state, "FAILED");
    EXPECT_EQ(js.tasks[1].exit_status, 3);
    EXPECT_EQ(js.tasks[1].reason, "NonZeroExitCode");
    const std::string summary = status_text(js);
    EXPECT_NE(summary.find("1 FAILED"), std::string::npos) << summary;
    EXPECT_NE(summary.find("2 COMPLETED"), std::string::npos) << summary;

    // With the comment farm submit writes, the cancelled-while-pending task 4
    // (no record) is reported MISSING, a failure.
    std::string with_comment = text;
    with_comment.insert(with_comment.find("   Priority="), "   Comment=snowfx-array=1-10:3\n");
    JobStatus js2 = summarise("1", parse_scontrol(with_comment));
    ASSERT_EQ(js2.tasks.size(), 4u);
    EXPECT_EQ(js2.tasks[1].task, 4);
    EXPECT_EQ(js2.tasks[1].state, "MISSING");
}

TEST(SlurmStatus, CancelledRunningTaskShowsSignal) {
    const std::string text =
        "JobId=12 ArrayJobId=11 ArrayTaskId=4 JobName=snowfx-x\n   JobState=CANCELLED Reason=None Dependency=(null)\n"
        "   Requeue=1 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=0:15\n   RunTime=00:00:03 TimeLimit=UNLIMITED\n";
    JobStatus js = summarise("11", parse_scontrol(text));
    ASSERT_EQ(js.tasks.size(), 1u);
    EXPECT_EQ(js.tasks[0].signal, 15);
    EXPECT_TRUE(js.any_failed());
    EXPECT_NE(status_text(js).find("signal 15"), std::string::npos);
}

TEST(Process, ExitCodesAndMissingPrograms) {
    EXPECT_EQ(run_process({"sh", "-c", "exit 3"}).exit_code, 3);
    EXPECT_EQ(run_process({"sh", "-c", "echo out; echo err >&2"}).out, "out\n");
    EXPECT_EQ(run_process({"/nonexistent/sbatch"}).exit_code, -1);
}
