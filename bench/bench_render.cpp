// Path-tracer throughput on the Stanford Dragon (871,414 triangles) on a
// ground plane under sun + Preetham sky at 1280×720:
//   1. raw Embree: rtcIntersect1 / rtcOccluded1 replaying the exact rays the
//      path tracer cast (recorded during a 1-thread render, in the order it
//      cast them: the wavefront traces a 16×16 tile's paths bounce by bounce,
//      so per tile and bounce its closest-hit rays in lane order (at the
//      first bounce the 4×4 blocks' camera rays, each block one packet),
//      then its shadow rays in lane order (the first bounce's sun rays of a
//      block, one packet, before the block's other shadow rays));
//   2. the path tracer's rays/s and samples/s, in the same run;
// ratio 2/1 (target >= 0.85) and the 1 -> 2 thread speed-up. Per thread
// count, replay and render alternate --repeat times (default 3): each pair's
// ratio, and their median (raw Embree swings between runs on a shared machine).
// Options (bench_render --help):
//   --images DIR: also renders preview PNGs of the dragon under sun + sky and
//   under a procedural HDR environment; --render-only: only the path-tracer
//   render (no recording, no replay), for profiling with perf; --fit: at 1
//   thread, over max_depth 0, 1, 2, 8 and 1, 2, 4 spp, the render's and the
//   replay's CPU time fitted as per frame + per camera sample + per ray
//   (least squares): how much of a ray's cost is per-sample work;
//   --classes: the replay's ns per ray for camera, other closest-hit and shadow
//   rays apart (to set beside a profile of the render's Embree calls);
//   --ab NAME: the change under test's A and B in one frame, its tiles in a
//   checkerboard, the median and spread of the B/A CPU times over frame
//   pairs, NAME "aa" the noise floor (bench_render_ab.h).
#include "bench_render_ab.h"
#include "bench_render_scene.h"
#include "harness/harness.h"
#include "render/api.h"
#include "render/geometry/embree_scene.h"
#include "render/integrator/integrator.h"
#include "scene/mesh_io.h"
#include "scene/param_reader.h"
#include "snowfx/common/constants.h"

#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <sys/resource.h>
#include <xmmintrin.h>
#include <pmmintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <iostream>
#include <vector>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_render", Kind::speed,
                 "Path-tracer ray rate on the Stanford Dragon at 1280x720 against raw Embree replaying the same rays (target >= 0.85), 1 and 2 threads.",
                 {{"spp", "2", "samples per pixel of the timed renders"},
                  {"repeat", "3", "replay + render pairs per thread count (the median is the figure)"},
                  {"images", "", "also render preview PNGs into this folder"},
                  {"render_only", "0", "only the path-tracer render on this many threads (for perf; SNOWFX_PERF_CTL=<fifo> gates the profile)"},
                  {"fit", "off", "1 thread: render and replay CPU fitted as per frame + per sample + per ray over max_depth 0..8, 1..4 spp"},
                  {"classes", "off", "replay's ns per ray for camera, other closest-hit and shadow rays apart"},
                  {"ab", "", "A/B of the switch under test (render::kAbSwitch), or aa: tiles of A and B in a checkerboard, B/A CPU time"},
                  {"ab_pairs", "8", "--ab: checkerboard frame pairs (colours swapped) per thread count"}});

namespace {

std::shared_ptr<TriangleMesh> sphere(float r, int seg) {
    auto m = std::make_shared<TriangleMesh>();
    const int rings = seg / 2;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i <= seg; ++i) {
            const float th = snowfx::common::kPiF * j / rings, ph = 2 * snowfx::common::kPiF * i / seg;
            const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            m->positions.push_back(r * n);
            m->normals.push_back(n);
        }
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < seg; ++i) {
            const uint32_t a = j * (seg + 1) + i, b = a + 1, c = a + seg + 2, d = a + seg + 1;
            for (uint32_t k : {a, c, b, a, d, c}) m->indices.push_back(k);
        }
    return m;
}

// Procedural HDR latitude-longitude map: blue gradient sky, a small very
// bright sun-like spot, darker ground.
std::string write_env_map(const std::string& dir) {
    const int W = 512, H = 256;
    std::vector<float> px(W * H * 3);
    const glm::vec3 spot = glm::normalize(glm::vec3(-0.6f, 0.45f, 0.5f));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float th = snowfx::common::kPiF * (y + 0.5f) / H, ph = 2 * snowfx::common::kPiF * (x + 0.5f) / W;
            const glm::vec3 d{std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph)};
            glm::vec3 c = d.y > 0 ? glm::mix(glm::vec3(0.9f, 0.95f, 1.0f), glm::vec3(0.25f, 0.45f, 0.9f), d.y)
                                  : glm::vec3(0.15f, 0.12f, 0.1f);
            if (glm::dot(d, spot) > std::cos(0.05f)) c = glm::vec3(400.0f, 360.0f, 300.0f);
            for (int k = 0; k < 3; ++k) px[3 * (y * W + x) + k] = c[k];
        }
    const std::string path = dir + "/bench_env.exr";
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(W, H, 3, OIIO::TypeDesc::FLOAT);
    out->open(path, spec);
    out->write_image(OIIO::TypeDesc::FLOAT, px.data());
    out->close();
    return path;
}

render::Film render_bench(const Bench& b, int spp, int threads, std::function<void(double)> progress = {}) {
    render::FrameJob job;
    job.progress = std::move(progress);
    job.scene = &b.scene;
    job.geometry = &b.geo;
    job.camera = b.scene.camera;
    job.spp = spp;
    job.seed = 1;
    job.threads = threads;
    return render::render_frame(job);
}


long minor_faults() {
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

// Wall and process CPU seconds of rtcIntersect1 / rtcOccluded1 over `rays`.
struct ReplayTime { double wall, cpu; };
ReplayTime replay(const render::RenderGeometry& rg, const std::vector<render::RecordedRay>& rays, int threads) {
    tbb::task_arena arena(threads);
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu_seconds();
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const render::Ray& ray = rays[i].ray;
                RTCRayHit rh;
                rh.ray.org_x = ray.o.x; rh.ray.org_y = ray.o.y; rh.ray.org_z = ray.o.z;
                rh.ray.dir_x = ray.d.x; rh.ray.dir_y = ray.d.y; rh.ray.dir_z = ray.d.z;
                rh.ray.tnear = 0; rh.ray.tfar = ray.tmax; rh.ray.time = ray.time;
                rh.ray.mask = 0xFFFFFFFFu; rh.ray.id = 0; rh.ray.flags = 0;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                if (rays[i].shadow) rtcOccluded1(rg.scene(), &ctx, &rh.ray);
                else rtcIntersect1(rg.scene(), &ctx, &rh);
            }
        });
    });
    return {seconds_since(t0), process_cpu_seconds() - cpu0};
}

// --classes: the replay's CPU time per ray class at 1 thread, each class
// replayed alone in its recorded order: camera rays (their origin is the
// pinhole), the other closest-hit rays, shadow rays.
void replay_classes(const render::RenderGeometry& rg, const std::vector<render::RecordedRay>& log, glm::vec3 eye) {
    std::vector<render::RecordedRay> cls[3];
    for (const auto& r : log) cls[r.shadow ? 2 : (r.ray.o == eye ? 0 : 1)].push_back(r);
    const char* names[3] = {"camera", "other closest-hit", "shadow"};
    for (int c = 0; c < 3; ++c) {
        double best = 1e30;
        for (int i = 0; i < 3; ++i) best = std::min(best, replay(rg, cls[c], 1).cpu);
        std::printf("classes: %-17s %8zu rays, %.1f ns/ray (best of 3)\n", names[c], cls[c].size(),
                    1e9 * best / double(cls[c].size()));
    }
}

// --fit: where the render's time goes, per camera sample and per ray. At 1
// thread, for max_depth 0, 1, 2 and 8 (rays per sample 1, 2.39, 2.61, 2.67:
// depth 0 is the camera ray alone) and 1, 2, 4 spp (two rounds), the
// render's CPU time T, its samples S and rays R; the replay's CPU time of
// the same rays (the 1-spp log of that depth: its ns per ray times R).
//   - Per depth, T = per frame + per sample · S (least squares over spp).
//     Depth 0 gives what a camera sample costs with its ray (camera, sampler,
//     filter, film sums, the ray's packet, first-hit record and AOVs); depth
//     8 minus depth 0, per extra ray, what every later ray costs (NEE,
//     shadow ray, BSDF, bounce): the replay's ns per ray for both beside them.
//   - T = c + a·S + b·R over all runs (render, replay and their difference):
//     a single per-ray cost b cannot hold camera rays and later rays at once
//     (the replay, which has no per-sample work, gets a < 0 from that mix).
struct Fit3 { double c, a, b; };
Fit3 least_squares(const std::vector<std::array<double, 3>>& x, const std::vector<double>& y) {
    double m[3][4] = {};  // normal equations [X'X | X'y]
    for (size_t i = 0; i < x.size(); ++i)
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) m[r][c] += x[i][r] * x[i][c];
            m[r][3] += x[i][r] * y[i];
        }
    for (int k = 0; k < 3; ++k) {  // Gauss-Jordan with partial pivoting
        int p = k;
        for (int r = k + 1; r < 3; ++r)
            if (std::abs(m[r][k]) > std::abs(m[p][k])) p = r;
        for (int c = 0; c < 4; ++c) std::swap(m[k][c], m[p][c]);
        for (int r = 0; r < 3; ++r) {
            if (r == k) continue;
            const double f = m[r][k] / m[k][k];
            for (int c = k; c < 4; ++c) m[r][c] -= f * m[k][c];
        }
    }
    return {m[0][3] / m[0][0], m[1][3] / m[1][1], m[2][3] / m[2][2]};
}

// Least-squares line y = c + s·x; returns s (c into *c).
double slope(const std::vector<double>& x, const std::vector<double>& y, double* c) {
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
    mx /= double(x.size());
    my /= double(x.size());
    for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    *c = my - sxy / sxx * mx;
    return sxy / sxx;
}

void fit_cost(Bench& b, const render::RenderGeometry& rg) {
    const int depths[] = {0, 1, 2, 8}, spps[] = {1, 2, 4};
    const int bench_depth = b.scene.render.max_depth;
    struct Depth { double ns_per_sample, rays_per_sample, replay_ns; };
    std::vector<Depth> per_depth;
    std::vector<std::array<double, 3>> x;  // 1, samples, rays (millions)
    std::vector<double> render_cpu, replay_cpu, extra;
    for (int depth : depths) {
        b.scene.render.max_depth = depth;
        std::vector<render::RecordedRay> log;
        log.reserve(3'000'000);
        render::g_ray_log = &log;
        render_bench(b, 1, 1);
        render::g_ray_log = nullptr;
        double replay_ns = 1e30;  // best of two: the replay has no per-sample work to fit
        for (int i = 0; i < 2; ++i) replay_ns = std::min(replay_ns, 1e9 * replay(rg, log, 1).cpu / double(log.size()));
        std::vector<double> samples_d, cpu_d;
        double rays_per_sample = 0;
        for (int round = 0; round < 2; ++round)
            for (int spp : spps) {
                const render::Film f = render_bench(b, spp, 1);
                const double rays = std::stod(f.metadata.at("snowfx:rays"));
                const double cpu = std::stod(f.metadata.at("snowfx:render_cpu_seconds"));
                const double samples = double(f.width) * f.height * spp;
                x.push_back({1.0, samples * 1e-6, rays * 1e-6});  // millions: a better-conditioned fit
                render_cpu.push_back(cpu);
                replay_cpu.push_back(1e-9 * replay_ns * rays);
                extra.push_back(cpu - replay_cpu.back());
                samples_d.push_back(samples);
                cpu_d.push_back(cpu);
                rays_per_sample = rays / samples;
                std::printf("fit: depth %d, %d spp | %.3f rays/sample | render CPU %.3f s, %.1f ns/ray | replay %.1f "
                            "ns/ray | ratio per CPU second %.3f\n",
                            depth, spp, rays / samples, cpu, 1e9 * cpu / rays, replay_ns, replay_ns / (1e9 * cpu / rays));
            }
        double per_frame;
        const double ns = 1e9 * slope(samples_d, cpu_d, &per_frame);
        per_depth.push_back({ns, rays_per_sample, replay_ns});
        std::printf("fit: depth %d: render CPU = %.4f s per frame + %.1f ns per sample (%.1f ns per ray; replay %.1f: "
                    "ratio %.3f without the per-frame part)\n",
                    depth, per_frame, ns, ns / rays_per_sample, replay_ns, replay_ns * rays_per_sample / ns);
    }
    b.scene.render.max_depth = bench_depth;
    const Depth& d0 = per_depth.front();
    const Depth& d8 = per_depth.back();
    const double later = d8.rays_per_sample - d0.rays_per_sample;
    std::printf("fit: a camera sample with its ray: render %.1f ns, replay %.1f ns | each later ray (%.3f per sample): "
                "render %.1f ns, replay %.1f ns\n",
                d0.ns_per_sample, d0.replay_ns, later, (d8.ns_per_sample - d0.ns_per_sample) / later,
                (d8.replay_ns * d8.rays_per_sample - d0.replay_ns * d0.rays_per_sample) / later);
    const char* names[3] = {"render", "replay", "render - replay"};
    const std::vector<double>* ys[3] = {&render_cpu, &replay_cpu, &extra};
    for (int k = 0; k < 3; ++k) {
        const Fit3 f = least_squares(x, *ys[k]);
        std::printf("fit: %-15s CPU = %.4f s per frame + %.1f ns per sample + %.1f ns per ray\n", names[k], f.c,
                    1e3 * f.a, 1e3 * f.b);
    }
}

}  // namespace

int run(Run& opt) {
    const int spp = int(opt.integer("spp"));
    const std::string images = opt.text("images");
    const int render_only = int(opt.integer("render_only"));
    const int repeat = int(opt.integer("repeat"));
    const bool fit = opt.yes("fit"), classes = opt.yes("classes");
    if (spp < 1 || repeat < 1 || render_only < 0) throw Error("spp and repeat: expected >= 1; render_only: >= 0");
    auto dragon = load_dragon();

    Bench b;
    setup(b, dragon, 1280, 720);
    sun_and_sky(b.scene);
    if (render_only > 0) {
        // Process CPU time and minor page faults from the first finished tile
        // (the scene is built by then) to the end: on a shared machine CPU
        // time is less disturbed by other jobs than the wall time. With
        // SNOWFX_PERF_CTL=<fifo> ("perf record -D -1 --control fifo:<fifo>")
        // the profile is enabled there too, so it holds the render alone.
        const char* perf_ctl = std::getenv("SNOWFX_PERF_CTL");
        FILE* ctl = perf_ctl ? std::fopen(perf_ctl, "w") : nullptr;
        double cpu0 = 0;
        long faults0 = 0;
        bool started = false;
        const render::Film f = render_bench(b, spp, render_only, [&](double) {
            if (started) return;
            started = true;
            if (ctl) { std::fputs("enable\n", ctl); std::fflush(ctl); }
            cpu0 = process_cpu_seconds();
            faults0 = minor_faults();
        });
        const double cpu = process_cpu_seconds() - cpu0;
        const long faults = minor_faults() - faults0;
        if (ctl) { std::fputs("disable\n", ctl); std::fclose(ctl); }
        const double rays = std::stod(f.metadata.at("snowfx:rays"));
        const double secs = std::stod(f.metadata.at("snowfx:render_seconds"));
        const double build = std::stod(f.metadata.at("snowfx:build_seconds"));
        std::printf("threads %d: path tracer %.2f Mrays/s, %.3f Msamples/s (%d spp, %.2f s + %.2f s build; render CPU "
                    "%.3f s, %ld minor page faults after the first tile)\n",
                    render_only, rays / secs / 1e6, double(f.width) * f.height * spp / secs / 1e6, spp, secs, build, cpu,
                    faults);
        return 0;
    }
    if (!opt.text("ab").empty()) {
        ab_compare(opt, opt.text("ab"), int(opt.integer("ab_pairs")),
                   [&](int threads) { return render_bench(b, spp, threads); });
        return 0;
    }

    // Record the rays of a 1-thread, 1-spp render.
    std::vector<render::RecordedRay> log;
    log.reserve(20'000'000);
    render::g_ray_log = &log;
    render_bench(b, 1, 1);
    render::g_ray_log = nullptr;
    size_t n_shadow = 0;
    for (auto& r : log) n_shadow += r.shadow;
    std::printf("recorded %zu rays (%zu shadow) from 1 spp\n", log.size(), n_shadow);

    // Raw Embree rates swing by a third between runs on a shared machine:
    // the replay and the render alternate `repeat` times per thread count,
    // each pair's ratio is reported and their median is the figure. The ratio
    // of the rates per CPU second (process CPU time: preemption by other
    // jobs does not count) is given too: it is what a dedicated machine sees.
    render::RenderGeometry rg(b.geo, [](const std::string&, const std::string&) { return 0; },
                              [](int) { return false; });
    if (fit) {
        fit_cost(b, rg);
        return 0;
    }
    if (classes) {
        replay_classes(rg, log, glm::vec3(b.scene.camera.position));
        return 0;
    }
    double raw_median[3] = {0, 0, 0}, samples_median[3] = {0, 0, 0};
    for (int threads : {1, 2}) {
        std::vector<double> raw, pt_rays, pt_samples, ratio, cpu_ratio;
        for (int i = 0; i < repeat; ++i) {
            const ReplayTime rt = replay(rg, log, threads);
            raw.push_back(double(log.size()) / rt.wall);
            const render::Film f = render_bench(b, spp, threads);
            const double rays = std::stod(f.metadata.at("snowfx:rays"));
            const double secs = std::stod(f.metadata.at("snowfx:render_seconds"));
            const double cpu = std::stod(f.metadata.at("snowfx:render_cpu_seconds"));
            pt_rays.push_back(rays / secs);
            pt_samples.push_back(double(f.width) * f.height * spp / secs);
            ratio.push_back(pt_rays.back() / raw.back());
            cpu_ratio.push_back((rays / cpu) / (double(log.size()) / rt.cpu));
            std::printf("threads %d, pair %d: raw Embree %.2f Mrays/s | path tracer %.2f Mrays/s, %.3f Msamples/s "
                        "(%d spp, %.2f s + %.2f s scene build) | ratio %.2f (per CPU second %.2f)\n",
                        threads, i + 1, raw.back() / 1e6, pt_rays.back() / 1e6, pt_samples.back() / 1e6, spp, secs,
                        std::stod(f.metadata.at("snowfx:build_seconds")), ratio.back(), cpu_ratio.back());
        }
        raw_median[threads] = median(raw);
        samples_median[threads] = median(pt_samples);
        std::printf("threads %d, median of %d: raw Embree %.2f Mrays/s | path tracer %.2f Mrays/s, %.3f Msamples/s | "
                    "ratio %.2f (min %.2f, max %.2f; per CPU second %.2f)\n",
                    threads, repeat, raw_median[threads] / 1e6, median(pt_rays) / 1e6, samples_median[threads] / 1e6,
                    median(ratio), *std::min_element(ratio.begin(), ratio.end()),
                    *std::max_element(ratio.begin(), ratio.end()), median(cpu_ratio));
        const std::string t = std::to_string(threads) + (threads == 1 ? " thread: " : " threads: ");
        opt.figure(t + "path tracer / raw Embree rays per second (median)", median(ratio), "x");
        opt.figure(t + "the same per CPU second (median)", median(cpu_ratio), "x");
        opt.figure(t + "path tracer samples per second (median)", samples_median[threads], "samples/s");
    }
    std::printf("speed-up 1 -> 2 threads (medians): raw %.2fx, path tracer %.2fx\n", raw_median[2] / raw_median[1],
                samples_median[2] / samples_median[1]);

    if (!images.empty()) {
        std::filesystem::create_directories(images);
        Bench p;
        setup(p, dragon, 640, 360);
        sun_and_sky(p.scene);
        render::Film f = render_bench(p, 64, 0);
        render::write_png(f, images + "/dragon_sun_sky.png", "ACES 1.0 SDR", 3.0);
        render::write_exr(f, images + "/dragon_sun_sky.exr");
        std::printf("dragon sun+sky: %.1f s, nan %llu\n", f.seconds, (unsigned long long)f.nan_samples);
        LightDesc env{"environment", defaults_of(render::light_params("environment"))};
        env.params.set("file", write_env_map(images));
        p.scene.lights = {env};
        f = render_bench(p, 64, 0);
        render::write_png(f, images + "/dragon_env.png", "ACES 1.0 SDR", 0.0);
        render::write_exr(f, images + "/dragon_env.exr");
        std::printf("dragon environment: %.1f s\n", f.seconds);

        // Material spheres: diffuse, coated diffuse, gold, ice; sun + sky.
        Bench m;
        m.scene.path = "materials.json";
        m.scene.render.width = 480;
        m.scene.render.height = 200;
        m.scene.render.max_depth = 12;
        m.scene.camera.position = {0, 0.9, 4.2};
        m.scene.camera.look_at = {0, 0.45, 0};
        m.scene.camera.fov = 30 * snowfx::common::kPi / 180;
        auto mat = [&](const std::string& name, const std::string& type) -> ParamSet& {
            m.scene.materials.push_back({name, type, defaults_of(render::material_params(type))});
            return m.scene.materials.back().params;
        };
        TextureDesc noise;
        noise.kind = "noise";
        noise.frequency = 2.0;
        noise.seed = 1;
        mat("ground", "diffuse").set("color", noise);
        mat("diffuse", "diffuse").set("color", constant_texture(glm::dvec3(0.7, 0.2, 0.15)));
        mat("coated", "coated_diffuse").set("color", constant_texture(glm::dvec3(0.1, 0.3, 0.6)));
        mat("gold", "conductor");
        mat("ice", "dielectric").set("ior", 1.31);
        const char* names[] = {"diffuse", "coated", "gold", "ice"};
        for (int i = 0; i < 4; ++i) {
            MeshObject o;
            o.name = names[i];
            o.mesh = sphere(0.4f, 96);
            o.material = names[i];
            o.placement.xf = glm::mat4(1);
            o.placement.xf[3] = glm::vec4(-1.35f + 0.9f * i, 0.4f, 0, 1);
            o.object_id = uint32_t(i + 2);
            m.geo.meshes.push_back(o);
        }
        MeshObject g;
        g.name = "ground";
        g.mesh = ground(50);
        g.material = "ground";
        g.object_id = 1;
        m.geo.meshes.push_back(g);
        sun_and_sky(m.scene);
        f = render_bench(m, 128, 0);
        render::write_png(f, images + "/materials_sun_sky.png", "ACES 1.0 SDR", 3.0);
        render::write_exr(f, images + "/materials_sun_sky.exr");
        std::printf("materials sun+sky: %.1f s, nan %llu\n", f.seconds, (unsigned long long)f.nan_samples);
    }
    return 0;
}
