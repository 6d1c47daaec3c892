// snowfx farm submit / status: render a frame range on Slurm as a job array
// (farm/sbatch_script.h) and summarise it from scontrol (farm/slurm_status.h).
#include "cli/support.h"
#include "farm/process.h"
#include "farm/sbatch_script.h"
#include "farm/slurm_status.h"
#include "frames/frames.h"
#include "io/output_file.h"
#include "scene/errors.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <thread>
#include <unistd.h>

namespace snowfx::cli {
namespace {
namespace fs = std::filesystem;

const char* kUsage =
    R"(usage: snowfx farm submit SCENE [--frames SPEC] [--chunk N] [--partition P] [--dry-run]
                          [-o PATTERN] [--spp N] [--seed S] [--threads N] [-D PATH=VALUE]...
                          [--log-dir DIR] [--cpus-per-task N] [--time LIMIT] [--job-name NAME]
                          [--snowfx PATH] [--checkpoint SECONDS] [--memory-limit GB]
                          [--allow-plugin-paths]
       snowfx farm status JOBID [--wait] [--timeout SECONDS]

submit  writes an `sbatch --array` script that renders SCENE's frames (default:
        the scene's range; frames outside it are dropped) in chunks of N
        (default 10) and submits it with sbatch; prints the job id on stdout.
        Each task runs `snowfx render SCENE --frames CHUNK --skip-existing
        --resume --checkpoint 60`, so submitting the same command again
        renders only missing frames, and a killed or requeued task continues
        its interrupted frame from NAME.partial.exr.
        A contiguous range becomes --array=FIRST-LAST:CHUNK (task id = first
        frame of its chunk); other lists index a table of chunks.
        --dry-run prints the script and submits nothing.
        --log-dir   script and task logs (default ./snowfx-farm)
        --snowfx    the snowfx the nodes run (default: this executable)
        --checkpoint seconds between checkpoints of a frame (default 60;
                    0: only SIGTERM/scancel flushes the partial frame)
        -o/--spp/--seed/--threads/-D, --memory-limit and
        --allow-plugin-paths are passed to every render. Values written
        into the script are checked (--job-name: letters, digits, . _ -;
        --partition, --time in Slurm's syntax; --log-dir without control
        characters, quotes or %): a newline cannot add lines to it.
status  summarises the job's tasks from `scontrol show job` (state, exit code
        or signal, run time, node). --wait polls until no task is pending or
        running (or --timeout, default 3600 s, passes).

Exit codes: 0 submitted / no task failed; 1 a task failed, was cancelled or
is missing (status); 2 usage; 3 scene invalid or job unknown; 4 script not
written; 5 sbatch/scontrol missing or refused the job.
)";

std::string self_path() {
    std::error_code ec;
    auto p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("snowfx") : p.string();
}

std::string timestamp() {
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
    return buf;
}

int submit(const std::vector<std::string>& args) {
    ArgReader r("farm", args);
    std::string scene_file, spec, log_dir = "snowfx-farm";
    int chunk = 10;
    bool dry_run = false;
    farm::JobOptions job;
    std::vector<Override> overrides;
    SceneOptions scene_options;
    bool explicit_name = false;
    while (!r.done()) {
        const std::string a = r.next();
        if (take_scene_option(r, a, std::nullopt, scene_options)) {  // passed on to every render
            job.render_args.push_back(a);
            if (a == "--memory-limit") job.render_args.push_back(std::to_string(*scene_options.memory_limit_gb));
            continue;
        }
        if (a == "--frames") spec = r.value(a);
        else if (a == "--chunk") chunk = r.int_value(a, 1, 1000000);
        else if (a == "--partition") job.partition = r.value(a);
        else if (a == "--dry-run") dry_run = true;
        else if (a == "-o" || a == "--output" || a == "--spp" || a == "--seed" || a == "--threads") {
            job.render_args.push_back(a);
            job.render_args.push_back(r.value(a));
        } else if (a == "--log-dir") log_dir = r.value(a);
        else if (a == "--cpus-per-task") job.cpus_per_task = r.int_value(a, 1, 4096);
        else if (a == "--time") job.time_limit = r.value(a);
        else if (a == "--job-name") job.job_name = r.value(a), explicit_name = true;
        else if (a == "--snowfx") job.snowfx = r.value(a);
        else if (a == "--checkpoint") job.checkpoint_seconds = r.int_value(a, 0, 86400);
        else if (a == "-D" || a == "--define") {
            const std::string v = r.value(a);
            overrides.push_back(parse_override(v));
            job.render_args.push_back("-D");
            job.render_args.push_back(v);
        } else if (a.size() > 2 && a.compare(0, 2, "-D") == 0) {
            overrides.push_back(parse_override(a.substr(2)));
            job.render_args.push_back(a);
        } else if (!a.empty() && a[0] == '-') r.fail("unknown option " + a);
        else if (scene_file.empty()) scene_file = a;
        else r.fail("one scene only (got \"" + scene_file + "\" and \"" + a + "\")");
    }
    if (scene_file.empty()) r.fail("missing SCENE");

    // Validate the scene now, not in 12 failing tasks later; it also gives the range.
    host::PluginRegistry plugins(scene_options.allow_plugin_paths);
    const Scene scene = load_cli_scene(scene_file, overrides, plugins, scene_options);
    const int first = scene.render.frame_start, last = scene.render.frame_end;
    std::vector<int> frames = spec.empty() ? parse_frame_spec(std::to_string(first) + "-" + std::to_string(last))
                                           : clamp_frames(parse_frame_spec(spec), first, last);
    if (frames.empty())
        r.fail("no frame of \"" + spec + "\" is inside the scene's range " + std::to_string(first) + "-" +
               std::to_string(last));
    farm::ArrayPlan plan;
    try {
        plan = farm::plan_array(frames, chunk);
    } catch (const std::invalid_argument& e) {
        r.fail(e.what());
    }

    if (job.snowfx.empty()) job.snowfx = self_path();
    job.scene = fs::absolute(scene_file).string();
    job.workdir = fs::current_path().string();
    job.log_dir = fs::absolute(log_dir).string();
    job.frames_description = format_frame_spec(frames);
    if (!explicit_name) job.job_name = farm::job_name_from("snowfx-" + fs::path(scene_file).stem().string());
    std::string script;
    try {  // values written into the script are checked: no line can be injected
        script = farm::sbatch_script(plan, job);
    } catch (const std::invalid_argument& e) {
        r.fail(e.what());
    }
    if (dry_run) {
        std::fputs(script.c_str(), stdout);
        return int(kExitOk);
    }

    std::error_code ec;
    fs::create_directories(job.log_dir, ec);
    if (ec) throw OutputError(job.log_dir + ": cannot create the log folder: " + ec.message());
    const std::string path = job.log_dir + "/" + job.job_name + "-" + timestamp() + "-" + std::to_string(getpid()) + ".sbatch";
    io::write_file_atomic(path, script);

    const farm::ProcessResult res = farm::run_process({"sbatch", "--parsable", path});
    if (res.exit_code != 0) {
        std::fprintf(stderr, "snowfx farm: error: sbatch %s: %s\n",
                     res.exit_code < 0 ? "is not installed (or not on PATH)" : "refused the job",
                     res.err.c_str());
        return int(kExitRuntime);
    }
    const std::string job_id = res.out.substr(0, res.out.find_first_of(";\n"));
    std::printf("%s\n", job_id.c_str());
    std::fprintf(stderr, "snowfx farm: submitted job %s: frames %s in %zu task(s) of %d (--array=%s)\n  script %s\n  logs   %s/%s-%s_*.log\n",
                 job_id.c_str(), job.frames_description.c_str(), plan.task_ids.size(), chunk, plan.array.c_str(),
                 path.c_str(), job.log_dir.c_str(), job.job_name.c_str(), job_id.c_str());
    return int(kExitOk);
}

int status(const std::vector<std::string>& args) {
    ArgReader r("farm", args);
    std::string job_id;
    bool wait = false;
    int timeout = 3600;
    while (!r.done()) {
        const std::string a = r.next();
        if (a == "--wait") wait = true;
        else if (a == "--timeout") timeout = r.int_value(a, 1, 10000000);
        else if (!a.empty() && a[0] == '-') r.fail("unknown option " + a);
        else if (job_id.empty()) job_id = a;
        else r.fail("one JOBID only");
    }
    if (job_id.empty()) r.fail("missing JOBID");
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
        const farm::ProcessResult res = farm::run_process({"scontrol", "show", "job", job_id});
        if (res.exit_code < 0) {
            std::fprintf(stderr, "snowfx farm: error: scontrol is not installed (or not on PATH)\n");
            return int(kExitRuntime);
        }
        if (res.exit_code != 0) throw InputError("job " + job_id + ": " + res.err.substr(0, res.err.find('\n')));
        const farm::JobStatus js = farm::summarise(job_id, farm::parse_scontrol(res.out));
        const bool timed_out = std::chrono::steady_clock::now() - t0 > std::chrono::seconds(timeout);
        if (!wait || js.finished() || timed_out) {
            std::fputs(farm::status_text(js).c_str(), stdout);
            if (js.any_failed()) return int(kExitFailed);
            if (wait && !js.finished()) {
                std::fprintf(stderr, "snowfx farm: job %s still running after %d s\n", job_id.c_str(), timeout);
                return int(kExitFailed);
            }
            return int(kExitOk);
        }
        std::this_thread::sleep_for(std::chrono::seconds(1));
    }
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("farm", [&] {
        if (args.empty()) throw UsageError("expected `farm submit` or `farm status` (see: snowfx farm --help)");
        const std::vector<std::string> rest(args.begin() + 1, args.end());
        if (args[0] == "submit") return submit(rest);
        if (args[0] == "status") return status(rest);
        throw UsageError("unknown farm command \"" + args[0] + "\" (expected submit or status)");
    });
}

const CommandRegistrar reg({"farm", "render frames on a Slurm cluster as a job array; job status", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
