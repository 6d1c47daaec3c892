// snowfx compare: statistical comparison of a render against a reference
// (stats/compare.h): per-pixel Welch Z-tests with a Sidak correction, plus
// whole-image and per-region mean tests.
#include "cli/support.h"
#include "scene/errors.h"
#include "stats/compare.h"
#include "stats/report.h"
#include "stats/selection.h"

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

namespace snowfx::cli {
namespace {

const char* kUsage =
    R"(usage: snowfx compare TEST.exr REFERENCE.exr [--alpha 0.01] [--min-accept 0.9975]
                      [--grid 4] [--region x0,y0,x1,y1] [--mask AOV[=ID]]
                      [--channels R,G,B] [--json] [--heatmap out.png]

Tests whether TEST renders the same image as REFERENCE, given the noise both
carry (their variance.R/G/B channels, written by snowfx render):
  pixel test  per pixel and channel z = (m_t - m_r) / sqrt(v_t + v_r), rejected
              below the Sidak-corrected level over all pixels x channels;
              passes when at least --min-accept of the pixels accept
              (default 0.9975, as Mitsuba 3's tests);
  mean tests  the whole selection and each cell of a --grid x --grid split,
              per channel, Sidak-corrected together at --alpha: small biases
              (a region 2 % too bright) show here, not per pixel.
Pixels where both images have zero variance accept when equal, else reject.
A NaN/Inf pixel in either image fails.

  --alpha A         family-wise false-positive rate of each family (default 0.01)
  --min-accept F    fraction of pixels that must accept (default 0.9975)
  --grid N          region mean tests on an N x N grid (default 4; 0 = none)
  --region, --mask  restrict every test to these pixels (as in snowfx stats;
                    the mask AOV is read from REFERENCE)
  --heatmap P.png   write |z| per pixel: grey up to the critical value, red
                    above, magenta NaN/Inf, blue not tested
  --json            machine-readable result on stdout

Exit codes: 0 pass, 1 statistical failure (the numbers are printed),
2 usage, 3 unreadable/mismatched images or no variance, 4 heat map not written.
)";

double parse_double(ArgReader& r, const std::string& option, double lo, double hi) {
    const std::string v = r.value(option);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(x > lo) || !(x < hi))
        r.fail(option + " expects a number in (" + std::to_string(lo) + ", " + std::to_string(hi) + "), got \"" + v + "\"");
    return x;
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("compare", [&] {
        ArgReader r("compare", args);
        std::vector<std::string> paths;
        std::optional<stats::Region> region;
        std::optional<stats::MaskSpec> mask;
        std::vector<std::string> channels = {"R", "G", "B"};
        stats::CompareOptions opt;
        std::string heatmap;
        bool json = false;
        while (!r.done()) {
            const std::string a = r.next();
            try {
                if (a == "--alpha") opt.alpha = parse_double(r, a, 0, 1);
                else if (a == "--min-accept") opt.min_accept_fraction = parse_double(r, a, 0, 1.0000001);
                else if (a == "--grid") opt.region_grid = r.int_value(a, 0, 64);
                else if (a == "--region") region = stats::parse_region(r.value(a));
                else if (a == "--mask") mask = stats::parse_mask(r.value(a));
                else if (a == "--channels") {
                    channels.clear();
                    std::stringstream in(r.value(a));
                    for (std::string c; std::getline(in, c, ',');) channels.push_back(c);
                } else if (a == "--heatmap") heatmap = r.value(a);
                else if (a == "--json") json = true;
                else if (!a.empty() && a[0] == '-') r.fail("unknown option " + a);
                else paths.push_back(a);
            } catch (const std::invalid_argument& e) {
                r.fail(e.what());
            }
        }
        if (paths.size() != 2) r.fail("expected TEST.exr REFERENCE.exr");
        if (channels.empty()) r.fail("--channels needs at least one channel");
        stats::CompareResult res;
        try {
            const stats::ExrImage test = stats::read_exr(paths[0]);
            const stats::ExrImage ref = stats::read_exr(paths[1]);
            if (test.width != ref.width || test.height != ref.height)
                throw stats::ImageError(paths[0] + " is " + std::to_string(test.width) + "x" +
                                        std::to_string(test.height) + " but " + paths[1] + " is " +
                                        std::to_string(ref.width) + "x" + std::to_string(ref.height));
            auto selected = stats::select_pixels(ref, region, mask);
            try {
                res = stats::compare(stats::estimates(test, channels), stats::estimates(ref, channels), selected, opt);
            } catch (const stats::ImageError& e) {
                throw stats::ImageError(paths[0] + " vs " + paths[1] + ": " + e.what());
            }
        } catch (const stats::ImageError& e) {
            throw InputError(e.what());
        }
        if (json) std::printf("%s\n", stats::compare_json(res, opt).dump(2).c_str());
        else std::printf("%s", stats::compare_text(res, opt).c_str());
        std::fflush(stdout);
        if (!heatmap.empty()) {
            try {
                stats::write_heatmap(res, heatmap);
            } catch (const stats::ImageError& e) {
                throw OutputError(e.what());
            }
        }
        return int(res.pass ? kExitOk : kExitFailed);
    });
}

const CommandRegistrar reg({"compare", "statistical test of a render against a reference (per-pixel Z-tests)", kUsage,
                            &run});

}  // namespace
}  // namespace snowfx::cli
