// What the generator cache saves on a farm: a static generator (snow cover)
// runs once per snowfx process; with the on-disk cache, every later process
// (farm chunk) reads the entry instead. Prints the generator's time, the
// entry's store/load times and size, and the saving for a 120-frame
// turntable rendered in chunks of 10 (12 processes).
//   bench_cache [SCENE]   (default tests/data/snow_turntable_120.json)
#include "cache/generator_cache.h"
#include "host/frame_builder.h"
#include "host/plugin_host.h"
#include "render/api.h"
#include "scene/scene_loader.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

using namespace snowfx;
using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
    const std::string file = argc > 1 ? argv[1] : std::string(SNOWFX_SOURCE_DIR) + "/tests/data/snow_turntable_120.json";
    host::PluginRegistry plugins;
    SceneSchemas s;
    s.material_types = render::material_types;
    s.material = render::material_params;
    s.light_types = render::light_types;
    s.light = render::light_params;
    s.generator = [&](const std::string& p, const std::string& g) -> const ParamTable& {
        return plugins.generator_params(p, g);
    };
    const Scene scene = load_scene(file, s, {});

    host::FrameBuilder builder(scene, plugins);
    auto t0 = Clock::now();
    cache::CachedOutput out;
    out.geometry = builder.generated(scene.render.frame_start);  // static generators run here, once
    const double t_generate = seconds_since(t0);

    const std::string dir = (std::filesystem::temp_directory_path() / "snowfx-bench-cache").string();
    std::filesystem::remove_all(dir);
    cache::GeneratorCache cache(dir);
    t0 = Clock::now();
    cache.store(1234, "bench", out);
    const double t_store = seconds_since(t0);
    double t_load = 1e30;
    for (int i = 0; i < 5; ++i) {
        t0 = Clock::now();
        auto hit = cache.load(1234, "bench");
        t_load = std::min(t_load, seconds_since(t0));
        if (!hit) {
            std::fprintf(stderr, "bench_cache: the entry did not load back\n");
            return 1;
        }
    }
    size_t triangles = 0;
    for (auto& m : out.geometry.meshes) triangles += m.mesh ? m.mesh->triangle_count() : 0;
    const auto bytes = std::filesystem::file_size(cache.path_of(cache.key(1234, "bench")));
    const int frames = scene.render.frame_end - scene.render.frame_start + 1, chunk = 10;
    const int processes = (frames + chunk - 1) / chunk;
    std::printf("scene %s: %d frames; static generator output %zu triangles\n", file.c_str(), frames, triangles);
    std::printf("generate %.3f s   cache store %.4f s   cache load %.4f s   entry %.2f MB\n", t_generate, t_store,
                t_load, bytes / 1e6);
    std::printf("%d frames in chunks of %d = %d processes: without the disk cache %.2f s of generation, with it "
                "%.2f s (1 generate + store, %d loads): saves %.2f s\n",
                frames, chunk, processes, processes * t_generate, t_generate + t_store + (processes - 1) * t_load,
                processes - 1, processes * t_generate - (t_generate + t_store + (processes - 1) * t_load));
    std::filesystem::remove_all(dir);
    return 0;
}
