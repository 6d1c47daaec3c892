// Benchmark (issue 5): the full-resolution Stanford Dragon (871,414 triangles)
// scaled x10 (about 2 m long) under 10 cm of snow: time and peak memory of
// deployment + occlusion + mold at voxel sizes 10, 5 and 2.5 mm, and the
// mold's triangle count.
//
// Each voxel size runs in its own child process (this program re-executed
// with one=MM), so each row's peak memory is that run's own high-water mark
// (the child's VmHWM, and the kernel's ru_maxrss from wait4 as a check). A
// child past the timeout is killed and reported. The machine's load average
// is printed with each row: other work on the 2 cores slows the figures.
// Needs assets/stanford-dragon/dragon_vrip.ply (run scripts/fetch-assets.sh).
#include "core/mesh.h"
#include "scan_input.h"
#include "cover/coverage.h"
#include "mold/mold.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <string>

using namespace snowfx::plugin;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_mold", Kind::speed,
                 "The 10x Stanford Dragon under 10 cm of snow: time and peak memory of deployment + occlusion + mold per voxel size.",
                 {{"stability", "on", "the cover's stability pass"},
                  {"timeout", "900", "seconds before a voxel size's process is killed"},
                  {"voxels", "10 5 2.5", "voxel sizes, mm, space-separated"},
                  {"vdb", "", "also write the level set to this .vdb file"},
                  {"one", "0", "internal: run one voxel size (mm) in this process"}});

namespace {

// This process's peak resident set (VmHWM), GB.
double vm_hwm_gb() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0 / 1024.0;
    return 0;
}

std::string load_average() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

// Child: one voxel size; prints one "RESULT ..." line.
int run_one(double mm, bool stability, const std::string& vdb) {
    const std::string path = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply";
    InputMesh dragon;
    auto t0 = Clock::now();
    if (!read_scan(path, dragon.positions, dragon.indices)) {
        std::fprintf(stderr, "bench_plugin_mold: cannot read %s: run scripts/fetch-assets.sh\n", path.c_str());
        return 1;
    }
    for (auto& p : dragon.positions) p *= 10.0f;  // ~2 m long
    dragon.name = "dragon";
    dragon.flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    dragon.normals = core::vertex_normals(dragon.positions, dragon.indices);
    const double load_s = seconds_since(t0);
    std::vector<InputMesh> scene = {std::move(dragon)};

    cover::CoverSettings cs;
    cs.depth = 0.10;
    cs.spread_deg = 10;
    cs.rays = 64;
    cs.sample_spacing = 0.004;  // the scan's own resolution (~2 mm edges) is kept where finer
    cs.stability = stability;
    mold::MoldSettings ms;
    ms.voxel_size = mm / 1000.0;
    ms.vdb_path = vdb;
    ms.memory_limit_gb = 0;  // measure, do not refuse
    auto a = Clock::now();
    auto cov = cover::compute_coverage(scene, cs, nullptr);
    const double cover_s = seconds_since(a);
    const double cover_gb = vm_hwm_gb();
    std::printf("DEPLOYED %.1f s, %.2f GB\n", cover_s, cover_gb);
    std::fflush(stdout);
    size_t samples = 0;
    std::vector<double> depths;
    for (const auto& c : cov.surfaces) {
        samples += c.positions.size();
        for (double t : c.thickness) if (t > 0) depths.push_back(t);
    }
    std::sort(depths.begin(), depths.end());
    const double p99 = depths.empty() ? 0 : depths[size_t(0.99 * double(depths.size() - 1))];
    const double dmax = depths.empty() ? 0 : depths.back();
    auto b = Clock::now();
    auto r = mold::build_mold(cov, scene, ms, cs.depth, nullptr);
    const double mold_s = seconds_since(b);
    std::string stages;
    for (const auto& [name, sec] : r.stage_seconds) stages += " " + name + "=" + std::to_string(int(std::lround(sec)));
    std::printf("STAGES%s\n", stages.c_str());
    std::printf("RESULT %g %.1f %.1f %.1f %.3f %.3f %zu %zu %d %.5f %.3f %zu %zu %.4f %.4f\n", mm, load_s, cover_s,
                mold_s, cover_gb, vm_hwm_gb(), r.mesh.indices.size() / 3, r.point_count, r.band_voxels, r.volume_m3,
                r.estimated_bytes / 1e9, r.clamped_vertices, samples, p99, dmax);
    return 0;
}

}  // namespace

int run(Run& opt) {
    const bool stability = opt.yes("stability");
    const double timeout_s = opt.number("timeout");
    const std::string vdb = opt.text("vdb");
    if (opt.number("one") > 0) return run_one(opt.number("one"), stability, vdb);
    std::vector<double> voxels_mm;
    {
        std::istringstream list(opt.text("voxels"));
        for (std::string w; list >> w;) {
            char* end = nullptr;
            const double mm = std::strtod(w.c_str(), &end);
            if (*end != '\0' || !(mm > 0)) throw Error("option voxels: expected positive sizes in mm, got \"" + w + "\"");
            voxels_mm.push_back(mm);
        }
    }
    opt.input(std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply", "run scripts/fetch-assets.sh");

    std::printf("Stanford dragon (871,414 triangles) x10, 10 cm of snow, spread 10 deg, 64 rays, sample spacing 4 mm, "
                "stability %s; each row its own process; 2 cores shared\n",
                stability ? "on" : "off");
    std::printf("%7s %9s %8s %8s %8s %8s %11s %8s %5s %9s %7s %8s  %s\n", "voxel", "deploy_s", "mold_s", "total_s",
                "peak_GB", "est_GB", "triangles", "spheres", "band", "volume", "clamped", "max_d_m", "load avg before");
    std::fflush(stdout);
    for (double mm : voxels_mm) {
        const std::string load = load_average();
        int out[2];
        if (pipe(out) != 0) throw Error("cannot create a pipe to the child process");
        const pid_t pid = fork();
        if (pid == 0) {
            dup2(out[1], STDOUT_FILENO);
            close(out[0]), close(out[1]);
            const std::string one = "one=" + std::to_string(mm), st = std::string("stability=") + (stability ? "on" : "off"),
                              file = "vdb=" + vdb;
            execl("/proc/self/exe", "bench_plugin_mold", one.c_str(), st.c_str(), file.c_str(), (char*)nullptr);
            _exit(127);
        }
        close(out[1]);
        auto start = Clock::now();
        std::string text;
        bool killed = false;
        int status = 0;
        rusage ru{};
        for (;;) {
            fd_set fds;
            FD_ZERO(&fds);
            FD_SET(out[0], &fds);
            timeval tv{1, 0};
            if (select(out[0] + 1, &fds, nullptr, nullptr, &tv) > 0) {
                char buf[4096];
                const ssize_t n = read(out[0], buf, sizeof buf);
                if (n > 0) text.append(buf, size_t(n));
                if (n == 0) break;
            }
            if (!killed && seconds_since(start) > timeout_s) kill(pid, SIGKILL), killed = true;
        }
        close(out[0]);
        wait4(pid, &status, 0, &ru);
        const double wall = seconds_since(start);
        const double kernel_peak_gb = ru.ru_maxrss / 1024.0 / 1024.0;
        const double cpu_s = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                             1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        const size_t at = text.find("RESULT ");
        if (killed || at == std::string::npos) {
            std::printf("%5.1fmm  did not finish: %s after %.0f s, %.0f CPU s (peak so far %.2f GB)%s  %s\n", mm,
                        killed ? "killed at the timeout" : "failed", wall, cpu_s, kernel_peak_gb,
                        WIFSIGNALED(status) ? (std::string(" signal ") + std::to_string(WTERMSIG(status))).c_str() : "",
                        load.c_str());
            const size_t dep = text.find("DEPLOYED ");
            if (dep != std::string::npos)
                std::printf("        (deployment had finished: %s)\n", text.substr(dep + 9, text.find('\n', dep) - dep - 9).c_str());
            std::fflush(stdout);
            continue;
        }
        double v, load_s, cover_s, mold_s, cover_gb, peak_gb, vol, est;
        size_t tris, spheres, clamped, samples;
        int band;
        double p99, dmax;
        std::sscanf(text.c_str() + at, "RESULT %lf %lf %lf %lf %lf %lf %zu %zu %d %lf %lf %zu %zu %lf %lf", &v, &load_s,
                    &cover_s, &mold_s, &cover_gb, &peak_gb, &tris, &spheres, &band, &vol, &est, &clamped, &samples,
                    &p99, &dmax);
        std::printf("%5.1fmm %9.1f %8.1f %8.1f %8.2f %8.2f %11zu %8zu %5d %9.4f %7zu %8.3f  %s\n", mm, cover_s, mold_s,
                    cover_s + mold_s, std::max(peak_gb, kernel_peak_gb), est, tris, spheres, band, vol, clamped, dmax,
                    load.c_str());
        const size_t st = text.find("STAGES");
        const std::string stages = st == std::string::npos ? "" : text.substr(st + 6, text.find('\n', st) - st - 6);
        std::printf("        (CPU %.0f s of the child, load included; load %.1f s not counted; peak after deployment %.2f GB; %zu covered samples; depth p99 "
                    "%.3f m; mold stages, s:%s)\n",
                    cpu_s, load_s, cover_gb, samples, p99, stages.c_str());
        std::fflush(stdout);
        char row[32];
        std::snprintf(row, sizeof row, "%g mm: ", mm);
        opt.figure(std::string(row) + "deployment + mold", cover_s + mold_s, "s");
        opt.figure(std::string(row) + "peak memory", std::max(peak_gb, kernel_peak_gb), "GB");
    }
    std::printf("load average after: %s\n", load_average().c_str());
    return 0;
}
