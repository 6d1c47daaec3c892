// A deterministic mutation fuzzer for the targets in this folder, for when
// libFuzzer is not the engine (GCC builds, CI's ASan + UBSan job):
//   fuzz_X CORPUS_DIR [--seconds S] [--runs N] [--seed K]
// runs every corpus file, then mutates them (bit flips, interesting bytes,
// insertions, deletions, duplicated ranges, dictionary tokens, awkward
// numbers in place of numbers, splices of two inputs; 1-4 stacked) with a
// seeded generator until S seconds or N runs pass: the same seed replays the
// same inputs. Before each run the input is kept, and a crash (a sanitizer
// report, an abort, an uncaught exception) writes it to crash-<hash> in the
// current folder and names it, so it can be replayed: fuzz_X crash-<hash>.
#include "fuzz_target.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

#ifdef SNOWFX_HAVE_SANITIZER_API  // built with -fsanitize (extra.cmake): its runtime is linked
#include <sanitizer/common_interface_defs.h>
#endif

namespace {

std::string g_current;  // the input being run

uint64_t fnv(const std::string& s) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

void save_crash() {
    char name[64];
    std::snprintf(name, sizeof name, "crash-%016llx", static_cast<unsigned long long>(fnv(g_current)));
    if (FILE* f = std::fopen(name, "wb")) {
        std::fwrite(g_current.data(), 1, g_current.size(), f);
        std::fclose(f);
    }
    std::fprintf(stderr, "fuzz: the failing input (%zu bytes) is in %s/%s\n", g_current.size(),
                 std::filesystem::current_path().c_str(), name);
}

extern "C" void on_signal(int sig) {
    save_crash();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

struct Rng {  // xorshift64*: deterministic across platforms
    uint64_t s;
    uint64_t next() {
        s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
        return s * 2685821657736338717ull;
    }
    size_t below(size_t n) { return n ? size_t(next() % n) : 0; }
};

const char* kNumbers[] = {"0", "-0", "1", "-1", "1e400", "-1e400", "1e308", "1e-400", "4294967295", "4294967296",
                          "18446744073709551615", "18446744073709551616", "9223372036854775807", "-9223372036854775808",
                          "2147483648", "65536", "nan", "inf", "0.5", "3"};

void mutate(std::string& s, Rng& r, const std::vector<std::string>& corpus) {
    const auto& dict = fuzz_dictionary();
    const int steps = 1 + int(r.below(4));
    for (int k = 0; k < steps; ++k) {
        const size_t at = r.below(s.size() + 1);
        switch (r.below(9)) {
        case 0:
            if (!s.empty()) s[r.below(s.size())] ^= char(1u << r.below(8));
            break;
        case 1: {
            static const char interesting[] = {0, '\xff', '"', '{', '}', '[', ']', ',', ':', '\n', ' ', '-', '9', '\\', '/'};
            if (!s.empty()) s[r.below(s.size())] = interesting[r.below(sizeof interesting)];
            break;
        }
        case 2: s.insert(at, 1, char(r.next())); break;
        case 3:
            if (!s.empty()) s.erase(r.below(s.size()), 1 + r.below(std::min<size_t>(s.size(), 64)));
            break;
        case 4:
            if (!s.empty()) {
                const size_t from = r.below(s.size()), len = 1 + r.below(std::min<size_t>(s.size() - from, 256));
                s.insert(at, s.substr(from, len));
            }
            break;
        case 5:
        case 6: s.insert(at, dict[r.below(dict.size())]); break;
        case 7: {  // a number replaced by an awkward one
            size_t b = at;
            while (b < s.size() && !(std::isdigit(static_cast<unsigned char>(s[b])) || s[b] == '-')) ++b;
            size_t e = b;
            while (e < s.size() && std::strchr("0123456789+-.eE", s[e])) ++e;
            if (e > b) s.replace(b, e - b, kNumbers[r.below(std::size(kNumbers))]);
            break;
        }
        case 8: {  // splice: our head, another input's tail
            const std::string& o = corpus[r.below(corpus.size())];
            s = s.substr(0, at) + o.substr(r.below(o.size() + 1));
            break;
        }
        }
        if (s.size() > (1u << 20)) s.resize(1u << 20);
    }
}

void run_one(const std::string& input) {
    g_current = input;
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(input.data()), input.size());
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR|FILE [--seconds S] [--runs N] [--seed K]\n", argv[0]);
        return 2;
    }
    double seconds = 10;
    uint64_t runs = ~uint64_t(0), seed = 1;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--runs")) runs = std::strtoull(argv[i + 1], nullptr, 10);
        else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
        else return std::fprintf(stderr, "unknown option %s\n", argv[i]), 2;
    }
    std::set_terminate([] {
        std::fprintf(stderr, "fuzz: an exception other than InputError escaped the target\n");
        if (auto e = std::current_exception()) {
            try {
                std::rethrow_exception(e);
            } catch (const std::exception& x) {
                std::fprintf(stderr, "fuzz:   %s\n", x.what());
            } catch (...) {
            }
        }
        save_crash();
        std::_Exit(1);
    });
    for (int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(s, on_signal);
#ifdef SNOWFX_HAVE_SANITIZER_API
    __sanitizer_set_death_callback(save_crash);
#endif
    std::vector<std::string> corpus;
    const std::filesystem::path root(argv[1]);
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(root)) {
        for (const auto& e : std::filesystem::directory_iterator(root))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());  // directory order varies: keep runs reproducible
    } else {
        files.push_back(root);  // replay one input
    }
    for (const auto& f : files) {
        std::ifstream in(f, std::ios::binary);
        corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (corpus.empty()) return std::fprintf(stderr, "fuzz: no corpus in %s\n", argv[1]), 1;
    for (const auto& c : corpus) run_one(c);
    if (!std::filesystem::is_directory(root)) return 0;
    Rng rng{seed * 0x9E3779B97F4A7C15ull + 1};
    const auto t0 = std::chrono::steady_clock::now();
    uint64_t n = 0;
    while (n < runs) {
        if ((n & 63) == 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
        std::string s = corpus[rng.below(corpus.size())];
        mutate(s, rng, corpus);
        run_one(s);
        ++n;
    }
    std::printf("fuzz %s: %zu corpus inputs and %llu mutations in %.1f s (seed %llu): no failure\n",
                std::filesystem::path(argv[0]).filename().c_str(), corpus.size(), static_cast<unsigned long long>(n),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                static_cast<unsigned long long>(seed));
    return 0;
}
