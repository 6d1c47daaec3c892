#include "stats/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace snowfx::stats {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

}  // namespace

nlohmann::json stats_json(const std::vector<ChannelStats>& stats, const std::string& source) {
    nlohmann::json j;
    j["std_error_source"] = source.empty() ? nlohmann::json(nullptr) : nlohmann::json(source);
    j["channels"] = nlohmann::json::array();
    for (const auto& s : stats)
        j["channels"].push_back({{"name", s.name},
                                 {"pixels", s.pixels},
                                 {"mean", num(s.mean)},
                                 {"std_dev", num(s.std_dev)},
                                 {"std_error", num(s.std_error)},
                                 {"min", num(s.min)},
                                 {"max", num(s.max)},
                                 {"nan", s.nan_count},
                                 {"inf", s.inf_count},
                                 {"zero_variance", s.zero_variance}});
    return j;
}

std::string stats_text(const std::vector<ChannelStats>& stats, const std::string& source) {
    std::string out = "channel  pixels      mean          std_dev       std_error     min           max           nan  inf\n";
    for (const auto& s : stats) {
        char line[256];
        std::snprintf(line, sizeof line, "%-8s %-11llu %-13.6g %-13.6g %-13.6g %-13.6g %-13.6g %-4llu %llu\n",
                      s.name.c_str(), (unsigned long long)s.pixels, s.mean, s.std_dev, s.std_error, s.min, s.max,
                      (unsigned long long)s.nan_count, (unsigned long long)s.inf_count);
        out += line;
    }
    out += source.empty() ? "std_error: n/a (no variance channels in the image)\n"
                          : "std_error: from the per-pixel variance stored in the image (" + source + ")\n";
    return out;
}

nlohmann::json compare_json(const CompareResult& r, const CompareOptions& o) {
    const PixelTest& p = r.pixel_test;
    nlohmann::json j;
    j["pass"] = r.pass;
    j["alpha"] = o.alpha;
    j["pixel_test"] = {{"pass", p.pass},
                       {"pixels", p.pixels},
                       {"accepted", p.accepted},
                       {"accepted_fraction", p.accepted_fraction},
                       {"min_accept_fraction", o.min_accept_fraction},
                       {"alpha_pixel", p.alpha_pixel},
                       {"z_critical", p.z_critical},
                       {"non_finite", p.non_finite},
                       {"zero_variance", p.zero_variance}};
    j["alpha_mean"] = r.alpha_mean;
    j["mean_tests"] = nlohmann::json::array();
    for (const auto& m : r.mean_tests)
        j["mean_tests"].push_back({{"where", m.where},
                                   {"channel", m.channel},
                                   {"pixels", m.pixels},
                                   {"test_mean", num(m.test_mean)},
                                   {"ref_mean", num(m.ref_mean)},
                                   {"std_error", num(m.std_error)},
                                   {"z", num(m.z)},
                                   {"p_value", m.p_value},
                                   {"pass", m.pass}});
    return j;
}

std::string compare_text(const CompareResult& r, const CompareOptions& o, int max_lines) {
    const PixelTest& p = r.pixel_test;
    std::string out = std::string(r.pass ? "PASS" : "FAIL") + "\n";
    out += "pixel test: " + std::to_string(p.accepted) + "/" + std::to_string(p.pixels) + " pixels accepted (" +
           fmt("%.4f", 100 * p.accepted_fraction) + " %, need " + fmt("%.2f", 100 * o.min_accept_fraction) +
           " %) at per-test alpha " + fmt("%.3g", p.alpha_pixel) + " (|z| > " + fmt("%.2f", p.z_critical) +
           " rejects; Sidak over pixels x channels, alpha " + fmt("%g", o.alpha) + ")" +
           (p.pass ? "" : "  <- FAIL") + "\n";
    if (p.non_finite) out += "  " + std::to_string(p.non_finite) + " pixel(s) with NaN/Inf\n";
    if (p.zero_variance) out += "  " + std::to_string(p.zero_variance) + " pixel(s) with zero variance in both images\n";
    std::vector<const MeanTest*> order;
    for (const auto& m : r.mean_tests) order.push_back(&m);
    std::stable_sort(order.begin(), order.end(), [](const MeanTest* a, const MeanTest* b) {
        if (a->pass != b->pass) return !a->pass;
        return std::fabs(a->z) > std::fabs(b->z);
    });
    size_t failed = 0;
    for (const auto& m : r.mean_tests) failed += m.pass ? 0 : 1;
    out += "mean tests: " + std::to_string(r.mean_tests.size() - failed) + "/" + std::to_string(r.mean_tests.size()) +
           " pass at per-test alpha " + fmt("%.3g", r.alpha_mean) + " (Sidak over image + regions x channels)\n";
    int shown = 0;
    for (const MeanTest* m : order) {
        if (shown++ >= max_lines) break;
        char line[256];
        std::snprintf(line, sizeof line, "  %-4s %-28s %-3s test %.6g ref %.6g diff %+.3g%% se %.3g z %+.2f p %.3g\n",
                      m->pass ? "ok" : "FAIL", m->where.c_str(), m->channel.c_str(), m->test_mean, m->ref_mean,
                      m->ref_mean != 0 ? 100 * (m->test_mean - m->ref_mean) / m->ref_mean : 0.0, m->std_error, m->z,
                      m->p_value);
        out += line;
    }
    return out;
}

}  // namespace snowfx::stats
