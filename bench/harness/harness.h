// The one harness every benchmark and survey in bench/ runs in: it owns
// main(), so each program only declares what it is and what it takes, and
// measures. Modelled on OpenImageIO's Benchmarker (repeat, report the
// median) and on the CLI's command registry (one declaration drives parsing,
// --help and docs/benchmarks.md).
//
//   A program:   SNOWFX_BENCHMARK("bench_mesh_io", Kind::speed, "Mesh import speed ...",
//                                 {{"mesh", "<assets>/stanford-dragon/dragon_vrip.ply", "ASCII PLY to import"}})
//                int run(snowfx::bench::Run& b) { ... b.figure("import best of 3", s, "s"); ... }
//   Its command line: NAME [--help] [--markdown] [--json FILE] [OPTION=VALUE | --OPTION VALUE | --OPTION=VALUE ...]
//   (--markdown prints its entry of docs/benchmarks/reference.md; a bare --FLAG is FLAG=on)
//
// Speed benchmarks print the figures an issue asks for, with ratios against
// a baseline measured in the same run; surveys (bench/surveys/) print the
// calibration tables behind a model's constants. Neither is run by ctest:
// speed is measured, not asserted. `--json FILE` also writes every figure
// (name, value, unit) for tracking across commits (temporary file + rename).
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::bench {

enum class Kind { speed, survey };

struct Option {
    std::string name;
    std::string fallback;  // "<assets>", "<source>", "<bin>" expand to the asset, source and binary folders
    std::string doc;
};

struct Benchmark {
    std::string name;
    Kind kind;
    std::string summary;
    std::vector<Option> options;
};

// A benchmark's failure (missing input, bad option): one line, exit status 1.
struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One figure as printed and as written to --json.
struct Figure {
    std::string name;
    double value;
    std::string unit;
};

class Run {
public:
    Run(const Benchmark& bench, std::vector<std::pair<std::string, std::string>> values);

    // An option's value (the declared fallback unless given); number() and
    // integer() throw Error naming the option when it does not parse.
    const std::string& text(const std::string& option) const;
    double number(const std::string& option) const;
    long integer(const std::string& option) const;
    bool yes(const std::string& option) const;  // 1/0, on/off, yes/no, true/false
    bool given(const std::string& option) const;
    // A list option's words: its value with ',' and ':' read as spaces.
    std::vector<std::string> words(const std::string& option) const;

    // An input file that must exist; throws Error saying how to get it.
    std::string input(const std::string& path, const std::string& how_to_get) const;

    // Prints "  name  value unit" and records it for --json.
    void figure(const std::string& name, double value, const std::string& unit);
    // Prints ours / baseline and records it (unit "x").
    void ratio(const std::string& name, double ours, double baseline);
    const std::vector<Figure>& figures() const { return figures_; }

    const Benchmark& benchmark() const { return bench_; }

private:
    const Option& declared(const std::string& option) const;
    const Benchmark& bench_;
    std::vector<std::pair<std::string, std::string>> values_;  // declared order
    std::vector<bool> given_;
    std::vector<Figure> figures_;
};

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double process_cpu_seconds();  // user + system, all threads of this process
double peak_rss_mb();          // this process's high-water mark so far
double median(std::vector<double> v);

// Runs fn() `repeats` times and returns the wall seconds of each run.
template <class F>
std::vector<double> time_repeats(int repeats, F&& fn) {
    std::vector<double> s;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = Clock::now();
        fn();
        s.push_back(seconds_since(t0));
    }
    return s;
}

// The folders the fallbacks' <assets> and <source> expand to.
std::string assets_dir();
std::string source_dir();

struct Registration {
    Registration(Benchmark b, int (*run)(Run&));
};

}  // namespace snowfx::bench

// Declares the program's benchmark; define `int run(snowfx::bench::Run&)` after it.
#define SNOWFX_BENCHMARK(NAME, KIND, SUMMARY, ...)                                                      \
    int run(snowfx::bench::Run&);                                                                       \
    static const snowfx::bench::Registration snowfx_bench_registration(                                 \
        snowfx::bench::Benchmark{NAME, snowfx::bench::KIND, SUMMARY, std::vector<snowfx::bench::Option> __VA_ARGS__}, \
        &run)
