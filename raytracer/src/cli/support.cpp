#include "cli/support.h"

#include "frames/frames.h"
#include "scene/errors.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace snowfx::cli {

std::string ArgReader::value(const std::string& option) {
    if (done()) fail(option + " needs a value");
    return next();
}

int ArgReader::int_value(const std::string& option, long long lo, long long hi) {
    std::string v = value(option);
    long long x = 0;
    auto r = std::from_chars(v.data(), v.data() + v.size(), x);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo || x > hi)
        fail(option + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got \"" + v + "\"");
    return int(x);
}

void ArgReader::fail(const std::string& what) const {
    throw UsageError(what + " (see: snowfx " + command_ + " --help)");
}

bool is_help(const std::string& arg) { return arg == "--help" || arg == "-h"; }

bool take_override(ArgReader& r, const std::string& arg, std::vector<Override>& out) {
    if (arg == "-D" || arg == "--define") {
        out.push_back(parse_override(r.value(arg)));
        return true;
    }
    if (arg.size() > 2 && arg.compare(0, 2, "-D") == 0) {
        out.push_back(parse_override(arg.substr(2)));
        return true;
    }
    return false;
}

bool take_scene_option(ArgReader& r, const std::string& arg, const std::optional<std::string>& inline_value,
                       SceneOptions& out) {
    if (arg == "--allow-plugin-paths") {
        if (inline_value) r.fail("--allow-plugin-paths takes no value");
        out.allow_plugin_paths = true;
        return true;
    }
    if (arg != "--memory-limit") return false;
    const std::string v = inline_value ? *inline_value : r.value(arg);
    char* end = nullptr;
    const double gb = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(gb >= 0 && gb <= 1e6))
        r.fail("--memory-limit expects gigabytes in [0, 1e6] (0: 80 % of the machine's memory), got \"" + v + "\"");
    out.memory_limit_gb = gb;
    return true;
}

int run_reporting_errors(const std::string& command, const std::function<int()>& body) {
    auto report = [&](const char* what, int code) {
        std::fflush(stdout);
        std::fprintf(stderr, "snowfx %s: error: %s\n", command.c_str(), what);
        return code;
    };
    try {
        return body();
    } catch (const UsageError& e) {
        return report(e.what(), kExitUsage);
    } catch (const FrameSpecError& e) {
        return report(e.what(), kExitUsage);
    } catch (const InputError& e) {
        return report(e.what(), kExitInput);
    } catch (const OutputError& e) {
        return report(e.what(), kExitOutput);
    } catch (const std::bad_alloc&) {
        return report("out of memory", kExitRuntime);
    } catch (const std::exception& e) {
        return report(e.what(), kExitRuntime);
    }
}

}  // namespace snowfx::cli
