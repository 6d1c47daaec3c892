// The price of subsurface scattering: samples per second of a snow-covered
// scene rendered with the "snow" material (random walk + facet lobe) versus
// the same scene with Lambertian snow, plus the walk statistics (mean walk
// length in bounces and metres, fraction of walks stopped at the bounce cap,
// energy lost there).
//
//   bench_snow [scene.json] [width height spp]
// Default scene: scenes/dragon.json if it and assets/ exist, else scenes/default.json.
// Every material named "snow" (or used by generators) is swapped.
#include "host/frame_builder.h"
#include "host/plugin_host.h"
#include "media/walk_counters.h"
#include "render/api.h"
#include "scene/param_reader.h"
#include "scene/scene_loader.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace snowfx;

namespace {

Scene load(const std::string& file, host::PluginRegistry& plugins) {
    SceneSchemas s;
    s.material_types = render::material_types;
    s.material = render::material_params;
    s.light_types = render::light_types;
    s.light = render::light_params;
    s.generator = [&plugins](const std::string& p, const std::string& g) -> const ParamTable& {
        return plugins.generator_params(p, g);
    };
    return load_scene(file, s);
}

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
    const auto t0 = std::chrono::steady_clock::now();
    render::Film f = render::render_frame(job);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double sps = double(w) * h * spp / sec;
    std::printf("%-10s %dx%d %d spp: %.2f s, %.0f samples/s\n", label, w, h, spp, sec, sps);
    const media::WalkStats ws = media::global_walk_counters().snapshot();
    if (ws.walks) {
        const glm::dvec3 loss = ws.cap_loss_fraction();
        std::printf("           walks %llu (%.2f per sample), mean %.1f bounces, mean path %.2f mm, capped %.4f%% of walks,"
                    " energy lost at the cap R %.2e G %.2e B %.2e of the exiting energy\n",
                    (unsigned long long)ws.walks, double(ws.walks) / (double(w) * h * spp), ws.mean_bounces(),
                    1e3 * ws.length / double(ws.walks), 100.0 * ws.capped_fraction(), loss.x, loss.y, loss.z);
    }
    return sps;
}

}  // namespace

int main(int argc, char** argv) {
    std::string file = std::string(SNOWFX_SOURCE_DIR) + "/scenes/default.json";
    const std::string dragon = std::string(SNOWFX_SOURCE_DIR) + "/scenes/dragon.json";
    if (std::filesystem::exists(dragon) && std::filesystem::exists(SNOWFX_ASSETS_DIR)) file = dragon;
    if (argc > 1) file = argv[1];
    int w = argc > 3 ? std::atoi(argv[2]) : 320, h = argc > 3 ? std::atoi(argv[3]) : 180;
    int spp = argc > 4 ? std::atoi(argv[4]) : 8;
    try {
        host::PluginRegistry plugins;
        Scene scene = load(file, plugins);
        host::FrameBuilder builder(scene, plugins);
        const FrameGeometry geo = builder.build(scene.render.frame_start);
        std::printf("scene %s\n", file.c_str());
        swap_snow(scene, "diffuse");
        const double lambert = render_once(scene, geo, w, h, spp, "lambertian");
        swap_snow(scene, "snow");
        const double snow = render_once(scene, geo, w, h, spp, "snow");
        std::printf("subsurface snow costs %.2fx the Lambertian render time\n", lambert / snow);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_snow: %s\n", e.what());
        return 1;
    }
    return 0;
}
