// How honest is the per-pixel variance every EXR carries, and how small a
// change can `snowfx compare` detect with it?
//
//   bench_variance [--snowfx BIN] [--scene FILE] [--size WxH] [--spp N] [--seeds S]
//                  [--ref-spp N] [-D path=value]... [--out DIR]
//
// Renders the scene (frame 1) with the given snowfx binary: a reference at
// --ref-spp (seed 1000) and S test renders at --spp (seeds 1..S). Prints
//   - honesty: the variance the renders report / the variance the S seeds
//     actually show, pooled over pixels and over the 4x4 grid's region means
//     (1 = honest; > 1 conservative; < 1 overconfident);
//   - false positives: how many of the S unchanged test renders fail
//     `compare` against the reference at alpha = 0.01 (default options);
//   - power: per seed, the smallest brightness change of the bottom-left
//     quarter (0.05 % steps) that `compare` detects; median and range.
// --snowfx selects the binary, so an older build is measured the same way
// (the baseline of a change); -D passes overrides (e.g. -D render/replicas=4).
#include "stats/compare.h"
#include "stats/exr_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace snowfx::stats;
namespace fs = std::filesystem;

namespace {

struct Options {
    std::string snowfx = SNOWFX_BIN;
    std::string scene = std::string(SNOWFX_SOURCE_DIR) + "/scenes/default.json";
    int width = 160, height = 90, spp = 16, seeds = 20, ref_spp = 256;
    std::vector<std::string> overrides;
    std::string out = "bench_variance_out";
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

int main(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) { std::fprintf(stderr, "bench_variance: %s needs a value\n", a.c_str()); std::exit(2); }
            return argv[++i];
        };
        if (a == "--snowfx") o.snowfx = next();
        else if (a == "--scene") o.scene = next();
        else if (a == "--size") { const std::string s = next(); std::sscanf(s.c_str(), "%dx%d", &o.width, &o.height); }
        else if (a == "--spp") o.spp = std::atoi(next().c_str());
        else if (a == "--seeds") o.seeds = std::atoi(next().c_str());
        else if (a == "--ref-spp") o.ref_spp = std::atoi(next().c_str());
        else if (a == "-D") o.overrides.push_back(next());
        else if (a == "--out") o.out = next();
        else { std::fprintf(stderr, "bench_variance: unknown option %s\n", a.c_str()); return 2; }
    }
    if (o.seeds < 3) { std::fprintf(stderr, "bench_variance: --seeds must be >= 3\n"); return 2; }
    try {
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
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_variance: %s\n", e.what());
        return 1;
    }
    return 0;
}
