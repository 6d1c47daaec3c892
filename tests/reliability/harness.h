// Running the snowfx command as a user (or an attacker) would, for the
// reliability tests: exit code or signal, stdout, stderr, wall time and
// the child's peak resident memory (wait4's ru_maxrss), with a hard
// timeout so a hang fails the test instead of stalling CI.
//
// SNOWFX_TEST_BIN / SNOWFX_TEST_PLUGIN_DIR override the executable and
// its plugin folder: pointed at an older build, the same tests show which
// defects that build has (each test was checked to fail there); set
// SNOWFX_TEST_RLIMIT_AS_MB then, so its runaway allocations stay bounded.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace reliability {

namespace fs = std::filesystem;

inline std::string snowfx_bin() {
    const char* e = std::getenv("SNOWFX_TEST_BIN");
    return e && *e ? e : SNOWFX_BIN;
}
inline std::string plugin_dir() {
    const char* e = std::getenv("SNOWFX_TEST_PLUGIN_DIR");
    return e && *e ? e : fs::path(SNOWFX_PLUGIN_PATH).parent_path().string();
}

struct Result {
    int code = -1;         // exit code, or -1 when killed by a signal
    int signal = 0;        // the signal that killed it (0: it exited)
    bool timed_out = false;
    std::string out, err;
    double seconds = 0;
    double rss_mb = 0;     // peak resident set, MiB
    std::string describe() const {
        return "exit " + std::to_string(code) + (signal ? " signal " + std::to_string(signal) : "") +
               (timed_out ? " (timed out, killed)" : "") + " after " + std::to_string(seconds) + " s, peak " +
               std::to_string(int(rss_mb)) + " MiB\nstderr: " + err.substr(0, 2000);
    }
};

struct RunOptions {
    double timeout = 60;                      // s, then SIGKILL
    std::map<std::string, std::string> env;   // added to the environment
    int send_signal = 0;                      // sent after signal_after seconds
    double signal_after = 0;
    double* signal_to_exit = nullptr;         // receives the seconds from the signal to the exit
    std::vector<std::string> prefix;          // e.g. {"unshare", "-rm", "sh", "-c", ...}: argv before snowfx
};

inline RunOptions within(double seconds, std::map<std::string, std::string> env = {}) {
    RunOptions o;
    o.timeout = seconds;
    o.env = std::move(env);
    return o;
}

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

// A fresh folder of the running test's own (ctest runs tests in parallel:
// two of them sharing "two_frames" removed each other's files).
inline std::string scratch(const std::string& name) {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string owner = t ? std::string(t->test_suite_name()) + "." + t->name() : "no_test";
    const fs::path d = fs::path(SNOWFX_TEST_TMP) / owner / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d.string();
}

inline void write_text(const std::string& path, const std::string& text) {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

// Runs argv (argv[0] = the program); stdout/stderr captured through files.
inline Result run_argv(const std::vector<std::string>& argv, const RunOptions& o = {}) {
    static int counter = 0;
    const std::string base = std::string(SNOWFX_TEST_TMP) + "/run_" + std::to_string(getpid()) + "_" + std::to_string(++counter);
    const std::string out = base + ".out", err = base + ".err";
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        setpgid(0, 0);
        const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int fi = open("/dev/null", O_RDONLY);
        dup2(fi, 0), dup2(fo, 1), dup2(fe, 2);
        for (auto& [k, v] : o.env) setenv(k.c_str(), v.c_str(), 1);
        // SNOWFX_TEST_RLIMIT_AS_MB caps the child's address space: running these
        // tests against an older build (whose defects allocate tens of GB) must
        // not push the shared machine into its OOM killer.
        if (const char* cap = std::getenv("SNOWFX_TEST_RLIMIT_AS_MB")) {
            const rlim_t bytes = rlim_t(std::strtoull(cap, nullptr, 10)) << 20;
            struct rlimit rl {bytes, bytes};
            setrlimit(RLIMIT_AS, &rl);
        }
        std::vector<char*> a;
        for (auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
        a.push_back(nullptr);
        execvp(a[0], a.data());
        _exit(127);
    }
    Result r;
    int status = 0;
    struct rusage ru {};
    bool signalled = false;
    std::chrono::steady_clock::time_point t_signal;
    for (;;) {
        const pid_t w = wait4(pid, &status, WNOHANG, &ru);
        if (w == pid) break;
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (o.send_signal && !signalled && t >= o.signal_after) {
            kill(pid, o.send_signal);
            signalled = true;
            t_signal = std::chrono::steady_clock::now();
        }
        if (t > o.timeout) {
            kill(-pid, SIGKILL);
            kill(pid, SIGKILL);
            r.timed_out = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const auto t1 = std::chrono::steady_clock::now();
    r.seconds = std::chrono::duration<double>(t1 - t0).count();
    if (o.signal_to_exit) *o.signal_to_exit = signalled ? std::chrono::duration<double>(t1 - t_signal).count() : -1;
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.rss_mb = double(ru.ru_maxrss) / 1024.0;
    r.out = slurp(out);
    r.err = slurp(err);
    std::remove(out.c_str());
    std::remove(err.c_str());
    return r;
}

// snowfx ARGS... (after o.prefix), with SNOWFX_CACHE=off unless set.
inline Result snowfx(const std::vector<std::string>& args, RunOptions o = {}) {
    std::vector<std::string> argv = o.prefix;
    argv.push_back(snowfx_bin());
    argv.insert(argv.end(), args.begin(), args.end());
    o.env.emplace("SNOWFX_CACHE", "off");
    return run_argv(argv, o);
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A small scene: a plane under a sky, `extra` spliced into the top object
// (e.g. R"("generators": [...])"), materials snow/ice/terrain defined.
inline std::string scene_text(const std::string& extra = "", const std::string& objects = "") {
    return std::string(R"({"snowfx": 1,
  "render": {"width": 16, "height": 16, "spp": 1, "output": "out.exr"},
  "camera": {"position": [0, 2, 4], "look_at": [0, 0, 0]},
  "materials": {"ground": {"type": "diffuse", "color": 0.5}, "snow": {"type": "diffuse", "color": 0.9},
                "ice": {"type": "diffuse", "color": 0.9}, "terrain": {"type": "diffuse", "color": 0.3}},
  "lights": [{"type": "sky", "radiance": [1, 1, 1]}],
  "objects": [)") + (objects.empty() ? R"({"type": "plane", "name": "ground", "material": "ground", "width": 2, "depth": 2})" : objects) +
           "]" + (extra.empty() ? "" : ",\n  " + extra) + "}\n";
}

inline std::string write_scene(const std::string& dir, const std::string& extra = "", const std::string& objects = "") {
    const std::string path = dir + "/scene.json";
    write_text(path, scene_text(extra, objects));
    return path;
}

// Reported in the test log (and the XML output): the figures the issue asks for.
inline void report(const std::string& what, const Result& r) {
    std::printf("[figure] %s: exit %d, %.2f s, peak RSS %.0f MiB\n", what.c_str(), r.code, r.seconds, r.rss_mb);
    ::testing::Test::RecordProperty(what + " seconds", std::to_string(r.seconds));
    ::testing::Test::RecordProperty(what + " peak_rss_mib", std::to_string(int(r.rss_mb)));
}

}  // namespace reliability
