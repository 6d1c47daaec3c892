// The price of subsurface scattering: samples per second of a snow-covered
// scene rendered with the "snow" material (random walk + facet lobe) versus
// the same scene with Lambertian snow, plus the walk statistics (mean walk
// length in bounces and metres, fraction of walks stopped at the bounce cap,
// energy lost there), and the subsurface snow again without the walks'
// occupancy grids (render/geometry/occupancy_grid.h: the same image, every
// boundary and host query asked).
// Default scene: scenes/dragon.json if the scanned assets exist, else
// scenes/default.json (the program says which it rendered).
// Every material named "snow" (or used by generators) is swapped.
#include "harness/harness.h"
#include "harness/scene_input.h"
#include "host/frame_builder.h"
#include "media/walk_counters.h"
#include "render/geometry/occupancy_grid.h"
#include "scene/param_reader.h"

#include <cstdio>
#include <filesystem>
#include <string>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_snow", Kind::speed,
                 "Samples per second with the subsurface snow material against the same scene with Lambertian snow; walk statistics.",
                 {{"scene", "", "scene file (default: scenes/dragon.json with the scanned assets, else scenes/default.json)"},
                  {"width", "320", "image width"},
                  {"height", "180", "image height"},
                  {"spp", "8", "samples per pixel"}});

namespace {

// Names of the materials the snow generators assign (and any called "snow").
bool is_snow_material(const Scene& scene, const std::string& name) {
    if (name == "snow") return true;
    for (const GeneratorDesc& g : scene.generators)
        if (g.material == name) return true;
    return false;
}

void swap_snow(Scene& scene, const std::string& type) {
    for (MaterialDesc& m : scene.materials) {
        if (!is_snow_material(scene, m.name)) continue;
        m.type = type;
        m.params = default_params(*render::material_params(type));
        if (type == "diffuse") {
            TextureDesc t;
            t.kind = "constant";
            t.value = glm::dvec3(0.96, 0.97, 0.98);  // ~ fresh snow's closed-form diffuse albedo
            m.params.set("color", t);
        }
    }
}

double render_once(const Scene& scene, const FrameGeometry& geo, int w, int h, int spp, const char* label) {
    Scene s = scene;
    s.render.width = w;
    s.render.height = h;
    render::FrameJob job;
    job.scene = &s;
    job.geometry = &geo;
    job.camera = s.camera;
    job.spp = spp;
    job.seed = 1;
    media::global_walk_counters().reset();
    render::reset_walk_grid_counts();
    const auto t0 = Clock::now();
    render::Film f = render::render_frame(job);
    const double sec = seconds_since(t0);
    const double sps = double(w) * h * spp / sec;
    std::printf("%-10s %dx%d %d spp: %.2f s, %.0f samples/s\n", label, w, h, spp, sec, sps);
    const media::WalkStats ws = media::global_walk_counters().snapshot();
    if (ws.walks) {
        const glm::dvec3 loss = ws.cap_loss_fraction();
        std::printf("           walks %llu (%.2f per sample), mean %.1f bounces, mean path %.2f mm, capped %.4f%% of walks,"
                    " energy lost at the cap R %.2e G %.2e B %.2e of the exiting energy\n",
                    (unsigned long long)ws.walks, double(ws.walks) / (double(w) * h * spp), ws.mean_bounces(),
                    1e3 * ws.length / double(ws.walks), 100.0 * ws.capped_fraction(), loss.x, loss.y, loss.z);
        const render::GridCounts hc = render::walk_grid_counts();
        auto pct = [](uint64_t part, uint64_t whole) { return whole ? 100.0 * double(part) / double(whole) : 0.0; };
        std::printf("           queries per walk: own boundary %.1f (%.1f%% skipped by its grid), hosts %.1f (%.1f%% skipped)\n",
                    double(hc.own_asked) / double(ws.walks), pct(hc.own_skipped, hc.own_asked),
                    double(hc.host_asked) / double(ws.walks), pct(hc.host_skipped, hc.host_asked));
    }
    return sps;
}

}  // namespace

int run(Run& b) {
    std::string file = b.text("scene");
    if (!b.given("scene")) {
        const std::string dragon = source_dir() + "/scenes/dragon.json";
        file = std::filesystem::exists(assets_dir() + "/stanford-dragon") ? dragon : source_dir() + "/scenes/default.json";
    }
    b.input(file, "pass scene=FILE");
    const int w = int(b.integer("width")), h = int(b.integer("height")), spp = int(b.integer("spp"));
    if (w < 1 || h < 1 || spp < 1) throw Error("width, height and spp: expected >= 1");
    host::PluginRegistry plugins;
    Scene scene = load_bench_scene(file, plugins);
    host::FrameBuilder builder(scene, plugins);
    const FrameGeometry geo = builder.build(scene.render.frame_start);
    std::printf("scene %s\n", file.c_str());
    swap_snow(scene, "diffuse");
    const double lambert = render_once(scene, geo, w, h, spp, "lambertian");
    swap_snow(scene, "snow");
    render::set_walk_grids_enabled(false);
    const double no_grid = render_once(scene, geo, w, h, spp, "no grids");
    render::set_walk_grids_enabled(true);
    const double snow = render_once(scene, geo, w, h, spp, "snow");
    b.figure("Lambertian snow", lambert, "samples/s");
    b.figure("subsurface snow", snow, "samples/s");
    b.figure("subsurface snow without walk grids", no_grid, "samples/s");
    b.ratio("subsurface snow's render time / Lambertian's", lambert, snow);
    b.ratio("render time with walk grids / without", no_grid, snow);
    return 0;
}
