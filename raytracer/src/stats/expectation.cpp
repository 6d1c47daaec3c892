#include "stats/expectation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace snowfx::stats {
namespace {

[[noreturn]] void bad(const std::string& text, const std::string& why) {
    throw std::invalid_argument("expectation \"" + text + "\": " + why +
                                " (expected e.g. mean(R)=0.80±4se, mean(G)=0.5+-0.01, max(B)=1±2%, nan(R)=0)");
}

double number(const std::string& text, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) bad(text, "\"" + s + "\" is not a number");
    return v;
}

}  // namespace

Expectation parse_expectation(const std::string& text) {
    Expectation e;
    e.text = text;
    const size_t open = text.find('('), close = text.find(')'), eq = text.find('=');
    if (open == std::string::npos || close == std::string::npos || eq == std::string::npos || !(open < close) ||
        !(close < eq))
        bad(text, "expected STAT(CHANNEL)=VALUE[±TOLERANCE]");
    e.stat = text.substr(0, open);
    e.channel = text.substr(open + 1, close - open - 1);
    if (e.channel.empty()) bad(text, "empty channel");
    if (close + 1 != eq) bad(text, "expected '=' right after ')'");
    const bool is_count = e.stat == "nan" || e.stat == "inf" || e.stat == "pixels";
    if (!is_count && e.stat != "mean" && e.stat != "std_dev" && e.stat != "min" && e.stat != "max")
        bad(text, "unknown statistic \"" + e.stat + "\"");
    std::string rhs = text.substr(eq + 1);
    size_t pm = rhs.find("±");
    size_t pm_len = 2;  // UTF-8 '±'
    if (pm == std::string::npos) {
        pm = rhs.find("+-");
        pm_len = 2;
    }
    if (pm == std::string::npos) {
        e.value = number(text, rhs);
        e.kind = Expectation::Tol::kExact;
        return e;
    }
    e.value = number(text, rhs.substr(0, pm));
    std::string tol = rhs.substr(pm + pm_len);
    if (tol.size() > 2 && tol.compare(tol.size() - 2, 2, "se") == 0) {
        if (e.stat != "mean") bad(text, "standard-error tolerances apply to mean() only");
        e.kind = Expectation::Tol::kStdErrors;
        tol.resize(tol.size() - 2);
    } else if (!tol.empty() && tol.back() == '%') {
        e.kind = Expectation::Tol::kRelative;
        tol.pop_back();
    } else {
        e.kind = Expectation::Tol::kAbsolute;
    }
    e.tolerance = number(text, tol);
    if (e.tolerance < 0) bad(text, "negative tolerance");
    return e;
}

ExpectationResult check_expectation(const Expectation& e, const std::vector<ChannelStats>& stats) {
    const ChannelStats* s = nullptr;
    for (const auto& c : stats)
        if (c.name == e.channel) s = &c;
    if (!s) throw std::invalid_argument("expectation \"" + e.text + "\": channel " + e.channel + " not measured");
    ExpectationResult r;
    if (e.stat == "mean") r.measured = s->mean;
    else if (e.stat == "std_dev") r.measured = s->std_dev;
    else if (e.stat == "min") r.measured = s->min;
    else if (e.stat == "max") r.measured = s->max;
    else if (e.stat == "nan") r.measured = double(s->nan_count);
    else if (e.stat == "inf") r.measured = double(s->inf_count);
    else r.measured = double(s->pixels);
    std::string how;
    switch (e.kind) {
        case Expectation::Tol::kExact: r.allowed = 0; break;
        case Expectation::Tol::kAbsolute: r.allowed = e.tolerance; break;
        case Expectation::Tol::kRelative:
            r.allowed = std::fabs(e.value) * e.tolerance / 100;
            how = " = " + std::to_string(e.tolerance).substr(0, 6) + " %";
            break;
        case Expectation::Tol::kStdErrors: {
            char b[64];
            std::snprintf(b, sizeof b, " = %g se of %.3g", e.tolerance, s->std_error);
            how = b;
            r.allowed = e.tolerance * s->std_error;
            break;
        }
    }
    const double diff = std::fabs(r.measured - e.value);
    // NaN standard error (no variance channels) or NaN mean: fail, never pass.
    r.pass = std::isfinite(r.measured) && std::isfinite(r.allowed) && diff <= r.allowed;
    char line[320];
    std::snprintf(line, sizeof line, "%s(%s) = %.6g (expected %.6g ± %.3g%s; off by %.3g%s): %s", e.stat.c_str(),
                  e.channel.c_str(), r.measured, e.value, r.allowed, how.c_str(), diff,
                  e.kind == Expectation::Tol::kStdErrors && s->std_error > 0
                      ? (" = " + std::to_string(diff / s->std_error).substr(0, 5) + " se").c_str()
                      : "",
                  r.pass ? "ok" : "FAIL");
    if (!std::isfinite(r.allowed)) r.message = std::string(line) + " (no variance channels: no standard error)";
    else r.message = line;
    return r;
}

}  // namespace snowfx::stats
