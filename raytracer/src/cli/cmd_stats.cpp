// snowfx stats: per-channel statistics of an EXR render (stats/channel_stats.h).
#include "cli/support.h"
#include "scene/errors.h"
#include "stats/channel_stats.h"
#include "stats/expectation.h"
#include "stats/report.h"
#include "stats/selection.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

namespace snowfx::cli {
namespace {

const char* kUsage =
    R"(usage: snowfx stats IMAGE.exr [--region x0,y0,x1,y1] [--mask AOV[=ID]] [--channels R,G,B] [--json]
                    [--expect EXPR]...

Per-channel statistics of the selected pixels: mean, std dev of the pixel
values, standard error of the mean (from the per-pixel variance of the
estimate that snowfx render stores in variance.R/G/B, not from the pixel
spread), min/max, and how many pixels are NaN or Inf (left out of the sums).

  --region x0,y0,x1,y1  pixels x0 <= x < x1, y0 <= y < y1 (y = 0 is the top row)
  --mask AOV            pixels where the AOV channel > 0.5 (a coverage mask)
  --mask AOV=ID         pixels where round(AOV) == ID (e.g. object_id.id=3)
  --channels LIST       comma-separated channels (default R,G,B)
  --json                machine-readable output on stdout
  --expect EXPR         assert on the statistics (repeatable), e.g.
                        mean(R)=0.80±4se (within 4 standard errors; "+-" = "±"),
                        mean(G)=0.5+-0.01, max(B)=1±2%, nan(R)=0

Exit codes: 0 ok (also when NaN/Inf pixels were found: they are reported,
use --expect "nan(R)=0" to fail on them), 1 an --expect failed (the numbers
are printed), 2 usage, 3 unreadable image / missing channel or AOV.
)";

std::vector<std::string> split_commas(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    return out;
}

int run(const std::vector<std::string>& args) {
    return run_reporting_errors("stats", [&] {
        ArgReader r("stats", args);
        std::string path;
        std::optional<stats::Region> region;
        std::optional<stats::MaskSpec> mask;
        std::vector<std::string> channels = {"R", "G", "B"};
        bool json = false;
        std::vector<stats::Expectation> expects;
        while (!r.done()) {
            const std::string a = r.next();
            try {
                if (a == "--region") region = stats::parse_region(r.value(a));
                else if (a == "--mask") mask = stats::parse_mask(r.value(a));
                else if (a == "--channels") channels = split_commas(r.value(a));
                else if (a == "--json") json = true;
                else if (a == "--expect") expects.push_back(stats::parse_expectation(r.value(a)));
                else if (!a.empty() && a[0] == '-') r.fail("unknown option " + a);
                else if (path.empty()) path = a;
                else r.fail("one image only (got \"" + path + "\" and \"" + a + "\")");
            } catch (const std::invalid_argument& e) {
                r.fail(e.what());
            }
        }
        if (path.empty()) r.fail("missing IMAGE.exr");
        if (channels.empty()) r.fail("--channels needs at least one channel");
        // Expected channels are measured even when --channels leaves them out.
        for (const auto& e : expects)
            if (std::find(channels.begin(), channels.end(), e.channel) == channels.end()) channels.push_back(e.channel);
        bool all_pass = true;
        try {
            const stats::ExrImage img = stats::read_exr(path);
            const stats::EstimateImage est = stats::estimates(img, channels);
            const auto result = stats::channel_stats(est, stats::select_pixels(img, region, mask));
            if (json) std::printf("%s\n", stats::stats_json(result, est.variance_source).dump(2).c_str());
            else std::printf("%s: %dx%d\n%s", path.c_str(), img.width, img.height,
                             stats::stats_text(result, est.variance_source).c_str());
            for (const auto& e : expects) {
                const auto check = stats::check_expectation(e, result);
                std::fprintf(json ? stderr : stdout, "expect %s\n", check.message.c_str());
                all_pass &= check.pass;
            }
        } catch (const stats::ImageError& e) {
            throw InputError(e.what());
        }
        return int(all_pass ? kExitOk : kExitFailed);
    });
}

const CommandRegistrar reg({"stats", "per-channel mean, std dev, standard error, NaN/Inf counts of an EXR", kUsage, &run});

}  // namespace
}  // namespace snowfx::cli
