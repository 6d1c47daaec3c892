// snowfx render SCENE [options]: renders frames of a scene to EXR (+ PNG preview).
#include "cli/render_command.h"

#include "cli/checkpoint.h"
#include "cli/signals.h"
#include "cli/support.h"
#include "frames/frames.h"
#include "cache/generator_cache.h"
#include "host/frame_builder.h"
#include "render/api.h"
#include "scene/errors.h"
#include "scene/memory_limit.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

namespace snowfx::cli {

namespace {

const char* kUsage =
    R"(usage: snowfx render SCENE [options]

Renders the frames of SCENE (a snowfx scene file, version 1) to linear float
EXR files with an 8-bit PNG preview beside each (through the scene's OCIO
view). Each file is written to a temporary name and renamed when complete,
so an output that exists is a finished frame. Output paths are printed on
stdout ("wrote out/default_0001.exr"); logs go to stderr.

options:
  --spp N              samples per pixel (overrides render/spp)
  --frames SPEC        frames to render: N, A-B, A-BxS (step) or comma lists
                       ("1-120x10,200"); frames outside the scene's range are
                       dropped. ':' is rejected (interleave in OpenCue, step
                       in Deadline Cloud).
  -o, --output PATTERN output EXR pattern; the last run of '#' becomes the
                       zero-padded frame number (out/shot_####.exr)
  --seed S             seed of the samples (overrides render/seed for the noise;
                       generators keep their own seed, so the snow stays the same)
  --threads N          worker threads (0: all cores; the image does not depend
                       on it)
  -D PATH=VALUE        override a scene value before validation, e.g.
                       -D render/spp=64 -D /objects/0/transform/scale=[2,2,2]
                       (VALUE is JSON, or else a string); repeatable
  --progress MODE      bar | line | alf | json | none (default: bar on a
                       terminal, line otherwise). line: "PROGRESS frame=..
                       frame_pct=.. total_pct=.. elapsed=..s eta=..s" at each
                       frame's start and end and every 10 s; alf: Tractor's
                       "ALF_PROGRESS n%" on each new percent
  --skip-existing      do not render frames whose EXR already exists
  --checkpoint SECONDS while a frame renders, write its completed pixels to
                       NAME.partial.exr every SECONDS (0: off, the default;
                       farm scripts use 60), so a hard kill (SIGKILL, node
                       loss) loses at most that much work (writes are spaced
                       to take at most ~5% of the time)
  --memory-limit GB    memory the render may use (default: the scene's
                       render/memory_limit_gb, else 80% of the machine's);
                       a film, object or generator output whose estimate
                       exceeds it is refused before it is allocated (exit 3)
  --allow-plugin-paths let the scene's generators name a plugin library by
                       path (default: names only, from $SNOWFX_PLUGIN_DIR or
                       the installation; a scene file cannot load code)
  --resume             continue a frame from NAME.partial.exr when it is a
                       checkpoint of this same render (scene content, frame,
                       spp, seed, resolution, filter, max_depth, snowfx and
                       plugin builds); the result is bit-identical to an
                       uninterrupted render. A checkpoint of another render
                       is ignored with a warning naming the differing key.

SIGINT, SIGTERM and SIGUSR1 stop the render: the partial frame is written to
NAME.partial.exr (never under the final name; --resume continues it) and
snowfx exits 128+signal. NAME.partial.exr is removed once NAME.exr is written.
Exit codes: 0 ok, 1 a frame failed, 2 usage, 3 scene/input, 4 output, 5 runtime.
)";

bool ends_with_exr(const std::string& s) {
    if (s.size() < 4) return false;
    std::string e = s.substr(s.size() - 4);
    for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e == ".exr";
}

void make_parent_dirs(const std::string& path) {
    auto parent = std::filesystem::path(path).parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw OutputError(path + ": cannot create folder " + parent.string() + ": " + ec.message());
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("render", [&] {
        RenderOptions o;
        o.progress = default_progress_mode();
        ArgReader r("render", args);
        std::vector<std::string> positional;
        while (!r.done()) {
            std::string a = r.next();
            std::optional<std::string> inline_value;  // --opt=VALUE (an empty one is an error, not "take the next")
            if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {
                inline_value = a.substr(a.find('=') + 1);
                a = a.substr(0, a.find('='));
            }
            auto val = [&](const std::string& opt) {
                if (!inline_value) return r.value(opt);
                if (inline_value->empty()) r.fail(opt + "= needs a value after '=' (e.g. " + opt + "=64)");
                return *inline_value;
            };
            auto flag = [&](const std::string& opt) {
                if (inline_value) r.fail(opt + " takes no value");
            };
            if (take_override(r, a, o.overrides)) continue;
            if (take_scene_option(r, a, inline_value, o.scene_options)) continue;
            if (a == "--spp") {
                std::string v = val(a);
                long long x = 0;
                auto res = std::from_chars(v.data(), v.data() + v.size(), x);
                if (res.ec != std::errc() || res.ptr != v.data() + v.size() || x < 1 || x > (1 << 24))
                    r.fail("--spp expects an integer in [1, 16777216], got \"" + v + "\"");
                o.spp = int(x);
            } else if (a == "--frames") {
                o.frames = val(a);
            } else if (a == "-o" || a == "--output") {
                o.output = val(a);
            } else if (a == "--seed") {
                std::string v = val(a);
                uint64_t s = 0;
                auto res = std::from_chars(v.data(), v.data() + v.size(), s);
                if (res.ec != std::errc() || res.ptr != v.data() + v.size())
                    r.fail("--seed expects a non-negative integer, got \"" + v + "\"");
                o.seed = s;
            } else if (a == "--threads") {
                std::string v = val(a);
                int t = -1;
                auto res = std::from_chars(v.data(), v.data() + v.size(), t);
                if (res.ec != std::errc() || res.ptr != v.data() + v.size() || t < 0 || t > 4096)
                    r.fail("--threads expects an integer in [0, 4096], got \"" + v + "\"");
                o.threads = t;
            } else if (a == "--progress") {
                o.progress = parse_progress_mode(val(a));
            } else if (a == "--skip-existing") {
                flag(a);
                o.skip_existing = true;
            } else if (a == "--resume") {
                flag(a);
                o.resume = true;
            } else if (a == "--checkpoint") {
                std::string v = val(a);
                int secs = -1;
                auto res = std::from_chars(v.data(), v.data() + v.size(), secs);
                if (res.ec != std::errc() || res.ptr != v.data() + v.size() || secs < 0 || secs > 86400)
                    r.fail("--checkpoint expects whole seconds in [0, 86400], got \"" + v + "\"");
                o.checkpoint_seconds = secs;
            } else if (!a.empty() && a[0] == '-' && a != "-") {
                r.fail("unknown option " + a);
            } else {
                positional.push_back(a);
            }
        }
        if (positional.size() != 1) r.fail(positional.empty() ? "missing SCENE" : "expected one SCENE, got " + std::to_string(positional.size()));
        o.scene_file = positional[0];
        if (o.output && !ends_with_exr(*o.output)) r.fail("-o expects an .exr pattern, got \"" + *o.output + "\"");
        return render_frames(o);
    });
}

const CommandRegistrar reg({"render", "render frames of a scene to EXR + PNG preview", kUsage, &run});

}  // namespace

std::string preview_path(const std::string& exr) { return exr.substr(0, exr.size() - 4) + ".png"; }
std::string partial_path(const std::string& exr) { return exr.substr(0, exr.size() - 4) + ".partial.exr"; }

namespace {

// The frames to render: --frames clamped to the scene's range, else all of it.
std::vector<int> frames_to_render(const RenderOptions& o, const Scene& scene) {
    const int first = scene.render.frame_start, last = scene.render.frame_end;
    std::vector<int> frames;
    if (!o.frames) {
        for (int f = first; f <= last; ++f) frames.push_back(f);
        return frames;
    }
    std::vector<int> asked = parse_frame_spec(*o.frames);
    frames = clamp_frames(asked, first, last);
    if (frames.size() != asked.size())
        std::fprintf(stderr, "snowfx render: %zu of the requested frames lie outside the scene's range %d-%d and are skipped\n",
                     asked.size() - frames.size(), first, last);
    if (frames.empty())
        throw UsageError("--frames " + *o.frames + ": no requested frame lies in the scene's range " +
                         std::to_string(first) + "-" + std::to_string(last));
    return frames;
}

// What every frame of one run shares.
struct FrameRun {
    const RenderOptions& o;
    const Scene& scene;
    host::FrameBuilder& builder;
    Progress& progress;
    const std::map<std::string, std::string>& identity;  // written into every frame and checkpoint
    const std::atomic<bool>& cancel;
};

int signal_exit() { return 128 + (cancel_signal() ? cancel_signal() : 15); }

// Renders frame `frame` (the i-th of the run) to `out`. Returns 0 when the
// frame is written, or the exit code of a signal that stopped it (its
// partial frame written beside `out` when possible). Throws what failed.
int render_one_frame(const FrameRun& run, int frame, size_t i, const std::string& out) {
    const RenderOptions& o = run.o;
    const Scene& scene = run.scene;
    Progress& progress = run.progress;
    FrameGeometry geometry = run.builder.build(frame);
    render::FrameJob job;
    job.scene = &scene;
    job.geometry = &geometry;
    job.camera = run.builder.camera(frame);
    job.frame = frame;
    job.spp = scene.render.spp;
    job.seed = scene.render.seed;
    job.threads = o.threads;
    job.progress = [&progress](double f) { progress.update(f); };
    job.cancel = &run.cancel;
    job.metadata = run.identity;
    job.metadata["snowfx:scene"] = o.scene_file;
    const std::string partial = partial_path(out);
    make_parent_dirs(out);

    // 1. Resume from a checkpoint of this same render, if asked.
    std::optional<render::Film> checkpoint;
    if (o.resume) checkpoint = load_checkpoint(partial, checkpoint_keys(job));
    const size_t resumed = checkpoint ? done_pixels(*checkpoint) : 0;
    const double resumed_fraction = double(resumed) / (double(scene.render.width) * scene.render.height);
    if (checkpoint) {
        job.resume = &*checkpoint;
        std::fprintf(stderr, "snowfx render: frame %d: resuming from %s (%.1f%% of the pixels done)\n", frame,
                     partial.c_str(), 100 * resumed_fraction);
    }
    // 2. Periodic checkpoints while it renders.
    if (o.checkpoint_seconds > 0) {
        job.checkpoint_seconds = o.checkpoint_seconds;
        job.checkpoint = [&partial, frame](const render::Film& snapshot) {
            try {
                render::write_exr(snapshot, partial);  // temp + rename: never half-written
            } catch (const std::exception& e) {
                std::fprintf(stderr, "snowfx render: warning: frame %d: checkpoint not written: %s\n", frame, e.what());
            }
        };
    }
    // 3. Render. The first record means the frame's rendering started.
    progress.begin_frame(frame, i, resumed_fraction);
    render::Film film = render::render_frame(job);
    checkpoint.reset();
    // 4. Stopped by a signal: keep what was done as the partial frame.
    if (film.partial) {
        try {
            render::write_exr(film, partial);
            progress.wrote(partial);
            std::fprintf(stderr, "snowfx render: stopped by signal %d; partial frame %d in %s\n", cancel_signal(),
                         frame, partial.c_str());
        } catch (const OutputError& e) {  // still the signal's exit: the farm requeues on it
            std::fprintf(stderr, "snowfx render: stopped by signal %d; partial frame %d not written: %s\n",
                         cancel_signal(), frame, e.what());
        }
        return signal_exit();
    }
    // 5. Write. The preview first: the EXR is what --skip-existing takes for a finished frame.
    render::write_png(film, preview_path(out), scene.render.view, scene.render.exposure);
    render::write_exr(film, out);
    // A complete frame supersedes the partial one an interrupted run left.
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    progress.end_frame();
    std::fprintf(stderr, "snowfx render: frame %d: %dx%d at %d spp in %.2fs\n", frame, film.width, film.height,
                 scene.render.spp, film.seconds);
    progress.wrote(out);
    progress.wrote(preview_path(out));
    return 0;
}

}  // namespace

int render_frames(const RenderOptions& o) {
    const std::atomic<bool>& cancel = install_cancel_handlers();
    host::PluginRegistry plugins(o.scene_options.allow_plugin_paths);
    SceneOptions scene_options = o.scene_options;
    scene_options.film = true;
    scene_options.checkpoints = o.checkpoint_seconds > 0 || o.resume;
    Scene scene = load_cli_scene(o.scene_file, o.overrides, plugins, scene_options);
    if (o.spp) scene.render.spp = *o.spp;
    if (o.seed) scene.render.seed = *o.seed;
    std::string pattern = o.output ? *o.output : scene.render.output;
    if (!ends_with_exr(pattern))
        throw InputError(o.scene_file + ": /render/output: expected an .exr file pattern, got \"" + pattern + "\"");

    const std::vector<int> frames = frames_to_render(o, scene);
    const bool multi_frame = scene.render.frame_end > scene.render.frame_start || frames.size() > 1;

    Progress progress(o.progress, frames.size());
    host::HostServices services;
    services.cancel = &cancel;
    services.memory_limit = memory_limit_bytes(scene.render.memory_limit_gb);
    // Static snow (cover, mold, grains) is cached on disk by its parameter
    // hash, so farm chunks and re-renders don't recompute it.
    services.cache_dir = cache::GeneratorCache::default_dir(pattern);
    host::FrameBuilder builder(scene, plugins, services);
    // A checkpoint resumes only with this identity. (Always written: a frame
    // interrupted by Ctrl-C without --checkpoint can still be resumed.)
    const std::map<std::string, std::string> identity = render_identity(scene, o.overrides, plugins);
    const FrameRun run{o, scene, builder, progress, identity, cancel};
    int failed = 0, first_failure_code = kExitOk;

    for (size_t i = 0; i < frames.size(); ++i) {
        if (cancel.load()) return signal_exit();
        const int frame = frames[i];
        const std::string out = expand_output_pattern(pattern, frame, multi_frame);
        if (o.skip_existing && std::filesystem::exists(out)) {
            std::fprintf(stderr, "snowfx render: frame %d: %s exists, skipped\n", frame, out.c_str());
            continue;
        }
        try {
            if (const int stopped = render_one_frame(run, frame, i, out)) return stopped;
        } catch (const host::GeneratorCancelled&) {
            std::fprintf(stderr, "snowfx render: stopped by signal %d while generating frame %d\n", cancel_signal(), frame);
            return signal_exit();
        } catch (const InputError&) {
            throw;  // the scene or an input file is wrong: every frame would fail
        } catch (const OutputError&) {
            throw;  // full disk, read-only folder...: later frames could not be saved either (exit 4)
        } catch (const std::exception& e) {
            if (cancel.load()) return signal_exit();
            std::fprintf(stderr, "snowfx render: frame %d failed: %s\n", frame, e.what());
            ++failed;
            if (!first_failure_code) first_failure_code = kExitRuntime;
        }
    }
    // A signal after the last frame completed: that frame is written, but the
    // run was still stopped.
    if (cancel.load()) return signal_exit();
    if (failed) {
        std::fprintf(stderr, "snowfx render: %d of %zu frames failed\n", failed, frames.size());
        return frames.size() == 1 ? first_failure_code : kExitFailed;
    }
    return kExitOk;
}

}  // namespace snowfx::cli
