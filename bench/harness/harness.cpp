// main() of every program in bench/: parses the declared options, prints
// --help from the declaration, runs the benchmark and writes --json.
#include "harness.h"

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace snowfx::bench {

namespace {

struct Registered {
    std::optional<Benchmark> bench;
    int (*run)(Run&) = nullptr;
};

Registered& registered() {
    static Registered r;
    return r;
}

std::string expand(std::string s) {
    for (const auto& [key, dir] : {std::pair<std::string, std::string>{"<assets>", assets_dir()},
                                   std::pair<std::string, std::string>{"<source>", source_dir()},
                                   std::pair<std::string, std::string>{"<bin>", SNOWFX_BIN_DIR}}) {
        for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + dir.size()))
            s.replace(at, key.size(), dir);
    }
    return s;
}

void print_help(const Benchmark& b) {
    std::printf("%s (%s)\n  %s\n\nusage: %s [--help] [--markdown] [--json FILE]%s\n", b.name.c_str(),
                b.kind == Kind::speed ? "speed benchmark" : "survey", b.summary.c_str(), b.name.c_str(),
                b.options.empty() ? "" : " [OPTION=VALUE ...]");
    if (!b.options.empty()) std::printf("\noptions (OPTION=VALUE, --OPTION VALUE or --OPTION=VALUE):\n");
    for (const Option& o : b.options)
        std::printf("  %-16s %s (default: %s)\n", o.name.c_str(), o.doc.c_str(),
                    o.fallback.empty() ? "none" : o.fallback.c_str());
}

// The program's entry in docs/benchmarks/reference.md (fallbacks unexpanded:
// the page is the same on every machine).
void print_markdown(const Benchmark& b) {
    std::printf("## %s\n\n%s %s\n", b.name.c_str(), b.kind == Kind::speed ? "Speed benchmark:" : "Survey:",
                b.summary.c_str());
    if (!b.options.empty()) {
        std::printf("\n| option | default | meaning |\n|---|---|---|\n");
        for (const Option& o : b.options)
            std::printf("| `%s` | %s | %s |\n", o.name.c_str(),
                        o.fallback.empty() ? "(none)" : ("`" + o.fallback + "`").c_str(), o.doc.c_str());
    }
    std::printf("\n");
}

std::string json_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        out += c;
    }
    return out;
}

// Temporary file + rename: a killed run never leaves half a file behind.
void write_json(const std::string& path, const Run& r) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp);
        if (!f) throw Error("--json " + path + ": cannot write " + tmp);
        f << "{\n  \"benchmark\": \"" << json_escape(r.benchmark().name) << "\",\n  \"figures\": [";
        const auto& fig = r.figures();
        for (size_t i = 0; i < fig.size(); ++i) {
            f << (i ? ",\n" : "\n") << "    {\"name\": \"" << json_escape(fig[i].name) << "\", \"value\": ";
            if (std::isfinite(fig[i].value)) f << fig[i].value; else f << "null";
            f << ", \"unit\": \"" << json_escape(fig[i].unit) << "\"}";
        }
        f << "\n  ]\n}\n";
        if (!f) throw Error("--json " + path + ": write failed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw Error("--json " + path + ": " + ec.message());
}

}  // namespace

Registration::Registration(Benchmark b, int (*run)(Run&)) {
    registered().bench = std::move(b);
    registered().run = run;
}

Run::Run(const Benchmark& bench, std::vector<std::pair<std::string, std::string>> given) : bench_(bench) {
    for (const Option& o : bench.options) values_.emplace_back(o.name, expand(o.fallback));
    given_.assign(values_.size(), false);
    for (auto& [name, value] : given) {
        auto it = std::find_if(values_.begin(), values_.end(), [&](const auto& v) { return v.first == name; });
        if (it == values_.end()) {
            std::string names;
            for (const Option& o : bench.options) names += (names.empty() ? "" : ", ") + o.name;
            throw Error("unknown option \"" + name + "\"; expected one of: " + (names.empty() ? "none" : names));
        }
        it->second = expand(value);
        given_[size_t(it - values_.begin())] = true;
    }
}

const Option& Run::declared(const std::string& option) const {
    for (const Option& o : bench_.options)
        if (o.name == option) return o;
    throw std::logic_error(bench_.name + " reads undeclared option " + option);
}

const std::string& Run::text(const std::string& option) const {
    declared(option);
    for (const auto& v : values_)
        if (v.first == option) return v.second;
    throw std::logic_error("unreachable");
}

std::vector<std::string> Run::words(const std::string& option) const {
    std::string s = text(option);
    for (char& ch : s)
        if (ch == ',' || ch == ':') ch = ' ';
    std::istringstream in(s);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

bool Run::given(const std::string& option) const {
    declared(option);
    for (size_t i = 0; i < values_.size(); ++i)
        if (values_[i].first == option) return given_[i];
    return false;
}

double Run::number(const std::string& option) const {
    const std::string& s = text(option);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw Error("option " + option + ": expected a number, got \"" + s + "\"");
    return v;
}

long Run::integer(const std::string& option) const {
    const double v = number(option);
    if (v != std::floor(v) || std::fabs(v) > 9e15)
        throw Error("option " + option + ": expected an integer, got \"" + text(option) + "\"");
    return long(v);
}

bool Run::yes(const std::string& option) const {
    const std::string& s = text(option);
    if (s == "1" || s == "on" || s == "yes" || s == "true") return true;
    if (s == "0" || s == "off" || s == "no" || s == "false") return false;
    throw Error("option " + option + ": expected on or off, got \"" + s + "\"");
}

std::string Run::input(const std::string& path, const std::string& how_to_get) const {
    if (!std::filesystem::exists(path)) throw Error(path + " is missing: " + how_to_get);
    return path;
}

void Run::figure(const std::string& name, double value, const std::string& unit) {
    figures_.push_back({name, value, unit});
    std::printf("  %-48s %12.6g %s\n", name.c_str(), value, unit.c_str());
    std::fflush(stdout);
}

void Run::ratio(const std::string& name, double ours, double baseline) {
    figure(name, baseline != 0 ? ours / baseline : std::nan(""), "x");
}

// User + system time of all threads: robust to other jobs sharing the cores.
double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double peak_rss_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string assets_dir() { return SNOWFX_ASSETS_DIR; }
std::string source_dir() { return SNOWFX_SOURCE_DIR; }

}  // namespace snowfx::bench

int main(int argc, char** argv) {
    using namespace snowfx::bench;
    const Registered& reg = registered();
    if (!reg.bench || !reg.run) {
        std::fprintf(stderr, "%s: no SNOWFX_BENCHMARK in this program\n", argv[0]);
        return 1;
    }
    const Benchmark& b = *reg.bench;
    std::vector<std::pair<std::string, std::string>> given;
    std::string json;
    try {
        for (int i = 1; i < argc; ++i) {
            std::string a = argv[i];
            if (a == "--help" || a == "-h") {
                print_help(b);
                return 0;
            }
            if (a == "--markdown") {
                print_markdown(b);
                return 0;
            }
            const bool dashed = a.rfind("--", 0) == 0;
            if (dashed) a = a.substr(2);
            const size_t eq = a.find('=');
            std::string name = a.substr(0, eq), value;
            std::replace(name.begin(), name.end(), '-', '_');  // --max-flat-gb is max_flat_gb
            if (eq != std::string::npos) {
                value = a.substr(eq + 1);
            } else if (dashed && (i + 1 == argc || std::string(argv[i + 1]).rfind("--", 0) == 0 ||
                                  std::string(argv[i + 1]).find('=') != std::string::npos)) {
                value = "on";  // a bare --flag
            } else if (dashed) {
                value = argv[++i];
            } else {
                throw Error("argument \"" + std::string(argv[i]) + "\": expected OPTION=VALUE or --OPTION VALUE (see --help)");
            }
            if (name == "json") json = value; else given.emplace_back(name, value);
        }
        Run run(b, given);
        std::printf("%s\n", b.name.c_str());
        const int status = reg.run(run);
        if (!json.empty()) write_json(json, run);
        return status;
    } catch (const Error& e) {
        std::fprintf(stderr, "%s: %s\n", b.name.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", b.name.c_str(), e.what());
        return 1;
    }
}
