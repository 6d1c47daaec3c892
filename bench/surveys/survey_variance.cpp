// How honest is the per-pixel variance every EXR carries, and how small a
// change can `snowfx compare` detect with it?
//
// Renders the scene (frame 1) with the given snowfx binary: a reference at
// ref_spp (seed 1000) and S test renders at spp (seeds 1..S). Prints
//   - honesty: the variance the renders report / the variance the S seeds
//     actually show, pooled over pixels and over the 4x4 grid's region means
//     (1 = honest; > 1 conservative; < 1 overconfident);
//   - false positives: how many of the S unchanged test renders fail
//     `compare` against the reference at alpha = 0.01 (default options);
//   - power: per seed, the smallest brightness change of the bottom-left
//     quarter (0.05 % steps) that `compare` detects; median and range.
// snowfx= selects the binary, so an older build is measured the same way
// (the baseline of a change); overrides= passes -D overrides (e.g.
// overrides=render/replicas=4).
#include "harness/harness.h"
#include "stats/compare.h"
#include "stats/exr_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace snowfx::stats;
using namespace snowfx::bench;
namespace fs = std::filesystem;

SNOWFX_BENCHMARK("survey_variance", Kind::survey,
                 "Is the variance every EXR carries honest, and how small a change does `snowfx compare` detect with it?",
                 {{"snowfx", "<bin>/snowfx", "the snowfx binary to measure"},
                  {"scene", "<source>/scenes/default.json", "scene file"},
                  {"size", "160x90", "image size, WxH"},
                  {"spp", "16", "samples per pixel of the test renders"},
                  {"seeds", "20", "test renders (seeds 1..S), >= 3"},
                  {"ref_spp", "256", "samples per pixel of the reference (seed 1000)"},
                  {"overrides", "", "scene overrides passed as -D, space-separated path=value"},
                  {"out", "bench_variance_out", "folder of the renders (a render of the same command is reused)"}});

namespace {

struct Options {
    std::string snowfx, scene;
    int width = 0, height = 0, spp = 0, seeds = 0, ref_spp = 0;
    std::vector<std::string> overrides;
    std::string out;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

EstimateImage render(const Options& o, int spp, int seed) {
    const std::string base = o.out + "/spp" + std::to_string(spp) + "_seed" + std::to_string(seed);
    std::string cmd = quote(o.snowfx) + " render " + quote(o.scene) + " --frames 1 --spp " + std::to_string(spp) +
                      " --seed " + std::to_string(seed) + " -D render/width=" + std::to_string(o.width) +
                      " -D render/height=" + std::to_string(o.height) + " --progress none";
    for (const std::string& d : o.overrides) cmd += " -D " + quote(d);
    cmd += " -o " + quote(base + "_####.exr") + " > " + quote(base + ".log") + " 2>&1";
    // A render of the same command already in --out is reused (the command is kept beside it).
    const std::string done = base + ".cmd";
    bool reuse = fs::exists(base + "_0001.exr") && fs::exists(done);
    if (reuse) {
        std::FILE* f = std::fopen(done.c_str(), "r");
        std::string old(4096, '\0');
        old.resize(f ? std::fread(old.data(), 1, old.size(), f) : 0);
        if (f) std::fclose(f);
        reuse = old == cmd;
    }
    if (!reuse) {
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("render failed: " + cmd);
        if (std::FILE* f = std::fopen(done.c_str(), "w")) { std::fputs(cmd.c_str(), f); std::fclose(f); }
    }
    return estimates(read_exr(base + "_0001.exr"), {"R", "G", "B"});
}

EstimateImage brighter(EstimateImage img, double k) {
    for (auto& c : img.channels)
        for (int y = img.height / 2; y < img.height; ++y)
            for (int x = 0; x < img.width / 2; ++x) {
                const size_t i = size_t(y) * img.width + x;
                c.mean[i] = float(c.mean[i] * k);
                c.var_of_mean[i] = float(c.var_of_mean[i] * k * k);
            }
    return img;
}

}  // namespace

int run(Run& b) {
    Options o;
    o.snowfx = b.input(b.text("snowfx"), "build snowfx or pass snowfx=BIN");
    o.scene = b.input(b.text("scene"), "pass scene=FILE");
    if (std::sscanf(b.text("size").c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 4 || o.height < 4)
        throw Error("option size: expected WxH of at least 4x4, got \"" + b.text("size") + "\"");
    o.spp = int(b.integer("spp"));
    o.seeds = int(b.integer("seeds"));
    o.ref_spp = int(b.integer("ref_spp"));
    if (o.spp < 1 || o.ref_spp < 1) throw Error("spp and ref_spp: expected >= 1");
    if (o.seeds < 3) throw Error("option seeds: expected >= 3");
    std::istringstream list(b.text("overrides"));
    for (std::string d; list >> d;) o.overrides.push_back(d);
    o.out = b.text("out");
    {
        fs::create_directories(o.out);
        const EstimateImage ref = render(o, o.ref_spp, 1000);
        std::vector<EstimateImage> tests;
        for (int s = 1; s <= o.seeds; ++s) tests.push_back(render(o, o.spp, s));
        const size_t n = size_t(o.width) * o.height;
        const int S = o.seeds;

        // Honesty, per pixel and per region mean (4x4 grid), all channels.
        double reported = 0, actual = 0, reg_reported = 0, reg_actual = 0;
        for (size_t c = 0; c < 3; ++c) {
            for (size_t p = 0; p < n; ++p) {
                double m = 0, v = 0;
                for (const auto& t : tests) m += t.channels[c].mean[p], v += t.channels[c].var_of_mean[p];
                m /= S;
                double ss = 0;
                for (const auto& t : tests) ss += std::pow(t.channels[c].mean[p] - m, 2);
                reported += v / S;
                actual += ss / (S - 1);
            }
            for (int gy = 0; gy < 4; ++gy)
                for (int gx = 0; gx < 4; ++gx) {
                    const int x0 = gx * o.width / 4, x1 = (gx + 1) * o.width / 4;
                    const int y0 = gy * o.height / 4, y1 = (gy + 1) * o.height / 4;
                    const double P = double(x1 - x0) * (y1 - y0);
                    std::vector<double> means;
                    double v = 0;
                    for (const auto& t : tests) {
                        double m = 0;
                        for (int y = y0; y < y1; ++y)
                            for (int x = x0; x < x1; ++x) {
                                m += t.channels[c].mean[size_t(y) * o.width + x];
                                v += t.channels[c].var_of_mean[size_t(y) * o.width + x] / (P * P);
                            }
                        means.push_back(m / P);
                    }
                    double mm = 0;
                    for (double m : means) mm += m / S;
                    double ss = 0;
                    for (double m : means) ss += (m - mm) * (m - mm);
                    reg_reported += v / S;
                    reg_actual += ss / (S - 1);
                }
        }

        const std::vector<unsigned char> all(n, 1);
        int false_positives = 0;
        std::vector<double> smallest;
        for (const auto& t : tests) {
            if (!compare(t, ref, all, {}).pass) ++false_positives;
            double d = 0;
            for (int step = 1; step <= 400; ++step)
                if (!compare(brighter(t, 1 + 0.0005 * step), ref, all, {}).pass) { d = 0.0005 * step; break; }
            smallest.push_back(d);
        }
        std::sort(smallest.begin(), smallest.end());
        std::printf("scene %s, %dx%d, %d spp, %d seeds, reference %d spp, binary %s\n", o.scene.c_str(), o.width,
                    o.height, o.spp, S, o.ref_spp, o.snowfx.c_str());
        for (const auto& d : o.overrides) std::printf("  -D %s\n", d.c_str());
        // Relative SE of a pooled variance ratio: sqrt(2 / dof) over the pooled degrees of freedom.
        std::printf("variance reported / actual: pixels %.3f, region means (4x4) %.3f +- %.3f\n", reported / actual,
                    reg_reported / reg_actual, reg_reported / reg_actual * std::sqrt(2.0 / (48.0 * (S - 1))));
        std::printf("noise: actual variance of a pixel mean, averaged over pixels and channels, %.4g\n",
                    actual / (3.0 * double(n)));
        std::printf("false positives at alpha 0.01: %d of %d unchanged renders\n", false_positives, S);
        std::printf("smallest detected brightening of the bottom-left quarter: median %.2f %%, range %.2f-%.2f %%\n",
                    100 * smallest[smallest.size() / 2], 100 * smallest.front(), 100 * smallest.back());
        b.figure("variance reported / actual, pixels", reported / actual, "x");
        b.figure("variance reported / actual, 4x4 region means", reg_reported / reg_actual, "x");
        b.figure("false positives at alpha 0.01", double(false_positives) / S, "of renders");
        b.figure("smallest detected brightening, median", 100 * smallest[smallest.size() / 2], "%");
    }
    return 0;
}
