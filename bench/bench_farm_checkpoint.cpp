// The cost of one frame checkpoint (docs/farm.md): writing a partial film
// through render::write_exr, zip-compressed (what snowfx does) and, for
// comparison, uncompressed. The film is a real render read back from EXR
// (argument; default out/default_0001.exr from scripts/render-default.sh)
// with the checkpoint layer added. Prints process CPU seconds (all threads:
// OpenEXR compresses on its own pool) and wall seconds per checkpoint; the
// overhead of --checkpoint N on C cores is about cpu / (N * C).
#include "harness/harness.h"
#include "render/api.h"
#include "stats/exr_image.h"

#include <cstdio>
#include <filesystem>

using namespace snowfx;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_farm_checkpoint", Kind::speed,
                 "CPU and wall seconds of one frame checkpoint (partial EXR), zip-compressed and uncompressed.",
                 {{"exr", "<source>/out/default_0001.exr", "a rendered frame whose size the film takes"},
                  {"repeats", "10", "checkpoints written per compression"}});

int run(Run& b) {
    const std::string in = b.input(b.text("exr"), "render the default scene first (scripts/render-default.sh), or pass exr=FILE");
    const int reps = int(b.integer("repeats"));
    if (reps < 1) throw Error("option repeats: expected >= 1");
    const stats::ExrImage img = stats::read_exr(in);
    render::Film film;
    film.width = img.width;
    film.height = img.height;
    const size_t n = img.pixel_count();
    for (size_t c = 0; c < img.channel_names.size(); ++c) {  // one layer per channel is enough for the file's size
        render::Film::Layer& l = film.layers[c < 3 ? "beauty" : "c" + std::to_string(c)];
        l.channels.push_back(img.channel_names[c]);
        l.data.insert(l.data.end(), img.channels[c].begin(), img.channels[c].end());
    }
    render::Film::Layer beauty;  // beauty interleaved R,G,B
    beauty.channels = {"R", "G", "B"};
    beauty.data.resize(3 * n);
    for (size_t p = 0; p < n; ++p)
        for (int c = 0; c < 3; ++c) beauty.data[3 * p + c] = img.channels[size_t(c)][p];
    film.layers["beauty"] = beauty;
    render::Film::Layer& ck = film.layers["checkpoint"];
    ck.channels = {"done", "nan"};
    ck.data.assign(2 * n, 0.0f);
    for (size_t p = 0; p < n / 2; ++p) ck.data[2 * p] = 1.0f;  // half done
    film.partial = true;

    const std::string out = (std::filesystem::temp_directory_path() / "bench_checkpoint.partial.exr").string();
    std::printf("checkpoint of a %dx%d film, %zu channels (%s)\n", film.width, film.height, img.channel_names.size() + 2,
                in.c_str());
    for (const char* compression : {"zip", "none"}) {
        film.metadata["compression"] = compression;  // write_exr passes metadata to the EXR header
        const double c0 = process_cpu_seconds();
        const double wall = median(time_repeats(reps, [&] { render::write_exr(film, out); }));
        const double cpu = (process_cpu_seconds() - c0) / reps;
        const std::string c = compression;
        b.figure(c + ": cpu per checkpoint", cpu, "s");
        b.figure(c + ": wall per checkpoint (median)", wall, "s");
        b.figure(c + ": file", std::filesystem::file_size(out) / 1e6, "MB");
        b.figure(c + ": overhead of --checkpoint 1 on 2 cores", 100 * cpu / 2, "%");
        b.figure(c + ": overhead of --checkpoint 60 on 2 cores", 100 * cpu / 120, "%");
    }
    std::filesystem::remove(out);
    return 0;
}
