// Figures for issue 8: the renderer's Embree scene with 1k / 10k / 100k / 1M
// instances of 6 procedural flake prototypes (the snow plugin's "flakes"
// generator, through the C ABI), two motion steps each, against the same
// flakes flattened into one mesh where that fits: scene build time, memory
// and samples per second of a 320×180 × 4 spp render.
// Each configuration runs in a fresh child process (this program re-executed
// with child=flat|instanced) so its peak RSS is its own.
#include "harness/harness.h"
#include "host/plugin_host.h"
#include "render/api.h"
#include "render/frame_scene.h"
#include "scene/mesh_io.h"
#include "scene/param_reader.h"

#include <glm/gtc/matrix_transform.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_instancing", Kind::speed,
                 "Embree scene with 1k-1M instances of 6 flake prototypes against the same flakes flattened: build time, memory, samples/s.",
                 {{"max_flat_gb", "4", "flattened runs projected above this many GB are skipped"},
                  {"child", "", "internal: flat or instanced, one configuration in this process"},
                  {"count", "0", "internal: the child's flake count"},
                  {"prototypes", "", "internal: the child's prototype PLY files, ';'-separated"}});

namespace {

constexpr int kWidth = 320, kHeight = 180, kSpp = 4, kPrototypes = 6;

size_t resident_bytes() {
    std::ifstream f("/proc/self/statm");
    size_t total = 0, resident = 0;
    f >> total >> resident;
    return resident * size_t(sysconf(_SC_PAGESIZE));
}
double peak_rss_bytes() { return peak_rss_mb() * 1048576.0; }

// 6 flake prototypes from the plugin (3 mm, ≤ 4000 triangles each), written as PLY for the children.
std::vector<std::string> make_prototypes(const std::string& dir) {
    auto plugin = host::Plugin::load(SNOWFX_PLUGIN_PATH);
    if (!plugin->find("flakes")) throw std::runtime_error(plugin->path() + ": no generator \"flakes\"");
    const std::vector<std::pair<const char*, double>> given = {
        {"flake_count", kPrototypes}, {"image_size", 0}, {"triangle_budget", 4000}, {"diameter", 0.003}};
    std::vector<snowfx_param_value> values;
    for (auto& [name, v] : given) {
        snowfx_param_value pv{};
        pv.struct_size = sizeof pv;
        pv.name = name;
        pv.type = SNOWFX_PARAM_FLOAT;
        pv.number[0] = v;
        values.push_back(pv);
    }
    snowfx_host host{};
    host.struct_size = sizeof host;
    snowfx_generate_input in{};
    in.struct_size = sizeof in;
    in.param_count = uint32_t(values.size());
    in.params = values.data();
    in.seed = 1;
    in.fps = 24;
    in.host = &host;
    const snowfx_plugin_api& api = plugin->api();
    snowfx_result* result = nullptr;
    if (api.generate("flakes", &in, &result) != SNOWFX_OK) throw std::runtime_error(std::string("flakes: ") + api.last_error());
    std::unique_ptr<snowfx_result, void (*)(snowfx_result*)> hold(result, api.release);
    const snowfx_output& out = *api.result_output(result);
    std::vector<std::string> paths;
    for (uint32_t k = 0; k < out.prototype_count; ++k) {
        const snowfx_mesh_out& m = out.prototypes[k];
        TriangleMesh t;
        t.name = "flake" + std::to_string(k);
        for (uint32_t v = 0; v < m.vertex_count; ++v)
            t.positions.push_back({m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]});
        t.indices.assign(m.indices, m.indices + 3 * m.triangle_count);
        paths.push_back(dir + "/" + t.name + ".ply");
        write_mesh(t, paths.back());
    }
    return paths;
}

// Falling flakes in a 3×2×4 m box 2–6 m in front of the camera: random prototype,
// orientation and scale 4–8 (1.2–2.4 cm, visible at 320×180), 1.5 m/s down and a
// tumble over a 1/48 s shutter (motion step 1 = shutter close).
InstanceSet snowfall(const std::vector<std::shared_ptr<const TriangleMesh>>& protos, size_t count) {
    InstanceSet is;
    is.name = "snowfall";
    is.object_id = 1;
    for (auto& p : protos) is.prototypes.push_back({p, ""});
    is.motion_steps = 2;
    is.prototype_ids.reserve(count);
    is.transforms.reserve(2 * count);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<float> u(0, 1);
    for (size_t i = 0; i < count; ++i) {
        is.prototype_ids.push_back(uint32_t(rng() % protos.size()));
        const glm::vec3 c((u(rng) - 0.5f) * 3, (u(rng) - 0.5f) * 2, -u(rng) * 4);
        const glm::vec3 axis = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f) + 1e-3f);
        const float angle = 6.2831853f * u(rng), scale = 4 + 4 * u(rng);
        for (int s = 0; s < 2; ++s) {
            glm::mat4 xf = glm::translate(glm::mat4(1), c + glm::vec3(0, -1.5f / 48 * float(s), 0));
            xf = glm::rotate(xf, angle + 0.2f * float(s), axis);
            is.transforms.push_back(glm::scale(xf, glm::vec3(scale)));
        }
    }
    return is;
}

Scene bench_scene() {
    Scene s;
    s.render.width = kWidth;
    s.render.height = kHeight;
    s.render.max_depth = 4;
    s.camera.position = {0, 0, 2};
    s.camera.look_at = {0, 0, -2};
    s.camera.shutter_open = 0;
    s.camera.shutter_close = 0.5;
    s.lights.push_back({"sun", default_params(*render::light_params("sun"))});
    return s;
}

// Child: one configuration; prints "RESULT <fields>" on stdout.
int run_child(bool flat, size_t count, const std::vector<std::string>& ply) {
    std::vector<std::shared_ptr<const TriangleMesh>> protos;
    for (auto& p : ply) protos.push_back(std::make_shared<TriangleMesh>(read_mesh(p)));
    const Scene scene = bench_scene();
    const size_t rss0 = resident_bytes();
    FrameGeometry g;
    g.instances.push_back(snowfall(protos, count));
    size_t triangles = 0;
    for (uint32_t p : g.instances[0].prototype_ids) triangles += protos[p]->triangle_count();
    if (flat) {
        g.meshes.push_back(flatten_instances(g.instances[0], "snowfall_flat"));
        g.instances.clear();
    }
    const size_t rss1 = resident_bytes();
    const auto t0 = Clock::now();
    auto fs = render::build_frame_scene(scene, g);
    const double build_s = seconds_since(t0);
    const size_t rss2 = resident_bytes();
    fs.reset();
    render::FrameJob job;
    job.scene = &scene;
    job.geometry = &g;
    job.camera = scene.camera;
    job.spp = kSpp;
    job.seed = 1;
    const render::Film film = render::render_frame(job);
    const double trace_s = std::stod(film.metadata.at("snowfx:render_seconds"));
    double mean = 0;
    for (size_t i = 0; i < film.layers.at("beauty").data.size(); ++i) mean += film.layers.at("beauty").data[i];
    mean /= double(film.layers.at("beauty").data.size());
    std::printf("RESULT %zu %.4f %.1f %.1f %.1f %.4f %.1f %.4f\n", triangles, build_s, (double(rss1) - double(rss0)) / 1e6,
                (double(rss2) - double(rss1)) / 1e6, peak_rss_bytes() / 1e6, trace_s,
                double(kWidth) * kHeight * kSpp / trace_s, mean);
    return 0;
}

struct Row {
    bool ok = false;
    size_t triangles = 0;
    double build_s = 0, geometry_mb = 0, scene_mb = 0, peak_mb = 0, trace_s = 0, sps = 0, mean = 0;
};

Row run_config(const std::string& self, bool flat, size_t count, const std::vector<std::string>& ply) {
    std::string cmd = self + " child=" + (flat ? "flat" : "instanced") + " count=" + std::to_string(count) + " 'prototypes=";
    for (size_t i = 0; i < ply.size(); ++i) cmd += (i ? ";" : "") + ply[i];
    cmd += "'";
    Row r;
    FILE* f = popen(cmd.c_str(), "r");
    if (!f) return r;
    char line[512];
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, "RESULT ", 7) == 0)
            r.ok = std::sscanf(line + 7, "%zu %lf %lf %lf %lf %lf %lf %lf", &r.triangles, &r.build_s, &r.geometry_mb,
                               &r.scene_mb, &r.peak_mb, &r.trace_s, &r.sps, &r.mean) == 8;
    r.ok = pclose(f) == 0 && r.ok;
    return r;
}

void print_row(const char* mode, size_t n, const Row& r) {
    std::printf("%-10s %8zu %12zu %9.3f %10.1f %10.1f %10.1f %12.3g %8.4f\n", mode, n, r.triangles, r.build_s,
                r.geometry_mb, r.scene_mb, r.peak_mb, r.sps, r.mean);
}

}  // namespace

int run(Run& b) {
    if (b.given("child")) {
        const std::string mode = b.text("child");
        if (mode != "flat" && mode != "instanced") throw Error("option child: expected flat or instanced");
        std::vector<std::string> ply;
        std::string list = b.text("prototypes");
        for (size_t at = 0; at <= list.size();) {
            const size_t end = std::min(list.find(';', at), list.size());
            if (end > at) ply.push_back(list.substr(at, end - at));
            at = end + 1;
        }
        return run_child(mode == "flat", size_t(b.integer("count")), ply);
    }
    {
        const double max_flat_gb = b.number("max_flat_gb");
        char tmpl[] = "/tmp/bench_instancing_XXXXXX";
        if (!mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary folder");
        const auto t0 = Clock::now();
        const std::vector<std::string> ply = make_prototypes(tmpl);
        size_t proto_tris = 0;
        for (auto& p : ply) proto_tris += read_mesh(p).triangle_count();
        std::printf("%d flake prototypes, %zu triangles in all (grown in %.1f s); render %dx%d x %d spp, 2 motion steps\n",
                    kPrototypes, proto_tris, seconds_since(t0), kWidth, kHeight, kSpp);
        std::printf("%-10s %8s %12s %9s %10s %10s %10s %12s %8s\n", "mode", "flakes", "triangles", "build_s",
                    "input_MB", "scene_MB", "peak_MB", "samples/s", "mean");
        char exe[4096] = {};
        if (readlink("/proc/self/exe", exe, sizeof exe - 1) <= 0) throw std::runtime_error("cannot find this program's path");
        const std::string self = exe;
        constexpr int kRuns = 4;
        const size_t counts[kRuns] = {1000, 10000, 100000, 1000000};
        Row inst[kRuns], flat[kRuns];
        for (int i = 0; i < kRuns; ++i) {
            inst[i] = run_config(self, false, counts[i], ply);
            if (inst[i].ok) print_row("instanced", counts[i], inst[i]);
            else std::printf("instanced %8zu  FAILED (child process)\n", counts[i]);
        }
        // Flattened: project from the smallest run's bytes per triangle before trying larger ones.
        double bytes_per_triangle = 0;
        for (int i = 0; i < kRuns; ++i) {
            const double tris = double(proto_tris) / kPrototypes * double(counts[i]);
            if (bytes_per_triangle > 0 && bytes_per_triangle * tris > max_flat_gb * 1e9) {
                std::printf("%-10s %8zu  skipped: projected %.1f GB (%.0f B/triangle x %.3g triangles) > %.1f GB\n",
                            "flattened", counts[i], bytes_per_triangle * tris / 1e9, bytes_per_triangle, tris, max_flat_gb);
                continue;
            }
            flat[i] = run_config(self, true, counts[i], ply);
            if (!flat[i].ok) { std::printf("flattened %8zu  FAILED (child process)\n", counts[i]); break; }
            print_row("flattened", counts[i], flat[i]);
            bytes_per_triangle = (flat[i].geometry_mb + flat[i].scene_mb) * 1e6 / double(flat[i].triangles);
        }
        std::printf("\nratios flattened / instanced (same flakes):\n");
        for (int i = 0; i < kRuns; ++i)
            if (inst[i].ok && flat[i].ok)
            {
                const std::string n = std::to_string(counts[i]) + " flakes, flattened / instanced: ";
                b.ratio(n + "memory (input + scene)", flat[i].geometry_mb + flat[i].scene_mb, inst[i].geometry_mb + inst[i].scene_mb);
                b.ratio(n + "peak RSS", flat[i].peak_mb, inst[i].peak_mb);
                b.ratio(n + "build time", flat[i].build_s, inst[i].build_s);
                b.ratio(n + "samples/s", flat[i].sps, inst[i].sps);
            }
        for (int i = 0; i < kRuns; ++i)
            if (inst[i].ok)
                std::printf("instanced %7zu: %.0f bytes per instance (input+scene)\n", counts[i],
                            (inst[i].geometry_mb + inst[i].scene_mb) * 1e6 / double(counts[i]));
        if (inst[kRuns - 1].ok) b.figure("1M instances: peak RSS (target < 1000)", inst[kRuns - 1].peak_mb, "MB");
        for (auto& p : ply) std::remove(p.c_str());
        rmdir(tmpl);
        return 0;
    }
}
