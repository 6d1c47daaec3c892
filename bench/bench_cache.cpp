// What the generator cache saves on a farm: a static generator (snow cover)
// runs once per snowfx process; with the on-disk cache, every later process
// (farm chunk) reads the entry instead. Prints the generator's time, the
// entry's store/load times and size, and the saving for a 120-frame
// turntable rendered in chunks of 10 (12 processes).
#include "cache/generator_cache.h"
#include "harness/harness.h"
#include "harness/scene_input.h"
#include "host/frame_builder.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_cache", Kind::speed,
                 "What the on-disk generator cache saves a farm: generate once, then load per chunk process.",
                 {{"scene", "<source>/tests/data/snow_turntable_120.json", "scene with a static generator"},
                  {"chunk", "10", "frames per farm process"}});

int run(Run& b) {
    const std::string file = b.input(b.text("scene"), "pass scene=FILE");
    host::PluginRegistry plugins;
    const Scene scene = load_bench_scene(file, plugins);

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
        if (!hit) throw Error("the cache entry did not load back");
    }
    size_t triangles = 0;
    for (auto& m : out.geometry.meshes) triangles += m.mesh ? m.mesh->triangle_count() : 0;
    const auto bytes = std::filesystem::file_size(cache.path_of(cache.key(1234, "bench")));
    const int frames = scene.render.frame_end - scene.render.frame_start + 1;
    const int chunk = int(b.integer("chunk"));
    if (chunk < 1) throw Error("option chunk: expected >= 1");
    const int processes = (frames + chunk - 1) / chunk;
    std::printf("scene %s: %d frames; static generator output %zu triangles\n", file.c_str(), frames, triangles);
    const double without = processes * t_generate, with = t_generate + t_store + (processes - 1) * t_load;
    b.figure("generate (static generators, once)", t_generate, "s");
    b.figure("cache store", t_store, "s");
    b.figure("cache load, best of 5", t_load, "s");
    b.figure("cache entry", bytes / 1e6, "MB");
    std::printf("%d frames in chunks of %d = %d processes (1 generate + store, %d loads):\n", frames, chunk, processes,
                processes - 1);
    b.figure("generation without the disk cache", without, "s");
    b.figure("generation with it", with, "s");
    b.figure("saved", without - with, "s");
    std::filesystem::remove_all(dir);
    return 0;
}
