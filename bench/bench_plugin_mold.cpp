// Benchmark: the full-resolution Stanford Dragon scaled x10 (about 2 m long)
// under 10 cm of snow: time and peak memory of deployment + occlusion + mold
// at voxel sizes 10, 5 and 2.5 mm, and the mold's triangle count.
//   bench_plugin_mold [voxel_mm ...]      (default: 10 5 2.5)
// Needs assets/stanford-dragon/dragon_vrip.ply (run scripts/fetch-assets.sh).
#include "core/mesh.h"
#include "cover/coverage.h"
#include "mold/mold.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace snowfx::plugin;

namespace {

// Minimal ASCII PLY reader (the Stanford scans): vertex x y z first, faces as lists.
bool read_ascii_ply(const std::string& path, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    std::ifstream f(path);
    if (!f) return false;
    std::string line;
    size_t nv = 0, nf = 0, vprops = 0;
    bool in_vertex = false;
    while (std::getline(f, line)) {
        std::istringstream s(line);
        std::string w;
        s >> w;
        if (w == "format" && line.find("ascii") == std::string::npos) return false;
        if (w == "element") {
            std::string what;
            size_t n;
            s >> what >> n;
            in_vertex = what == "vertex";
            if (in_vertex) nv = n; else if (what == "face") nf = n;
        } else if (w == "property" && in_vertex) {
            ++vprops;
        } else if (w == "end_header") {
            break;
        }
    }
    pos.resize(nv);
    for (size_t i = 0; i < nv; ++i) {
        std::getline(f, line);
        std::istringstream s(line);
        s >> pos[i].x >> pos[i].y >> pos[i].z;
    }
    for (size_t i = 0; i < nf; ++i) {
        std::getline(f, line);
        std::istringstream s(line);
        size_t k;
        s >> k;
        std::vector<uint32_t> poly(k);
        for (auto& v : poly) s >> v;
        for (size_t t = 1; t + 1 < k; ++t) idx.insert(idx.end(), {poly[0], poly[t], poly[t + 1]});
    }
    (void)vprops;
    return bool(f);
}

double peak_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string path = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply";
    InputMesh dragon;
    auto t0 = std::chrono::steady_clock::now();
    if (!read_ascii_ply(path, dragon.positions, dragon.indices)) {
        std::fprintf(stderr, "bench_plugin_mold: cannot read %s: run scripts/fetch-assets.sh\n", path.c_str());
        return 1;
    }
    for (auto& p : dragon.positions) p *= 10.0f;  // ~2 m long
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& p : dragon.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    dragon.name = "dragon";
    dragon.flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    dragon.normals = core::vertex_normals(dragon.positions, dragon.indices);
    double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("dragon: %zu triangles, %.2f x %.2f x %.2f m, loaded in %.1f s\n", dragon.indices.size() / 3,
                hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, load_s);
    std::vector<InputMesh> scene = {dragon};
    std::vector<double> voxels_mm = {10, 5, 2.5};
    if (argc > 1) {
        voxels_mm.clear();
        for (int i = 1; i < argc; ++i) voxels_mm.push_back(std::atof(argv[i]));
    }
    std::printf("%8s %10s %10s %10s %10s %12s %12s\n", "voxel", "cover_s", "mold_s", "total_s", "peak_MB", "triangles",
                "volume_m3");
    for (double mm : voxels_mm) {
        cover::CoverSettings cs;
        cs.depth = 0.10;
        cs.spread_deg = 10;
        cs.rays = 64;
        cs.sample_spacing = 0.004;  // the scan's own resolution (~2 mm edges) is kept where finer
        mold::MoldSettings ms;
        ms.voxel_size = mm / 1000.0;
        auto a = std::chrono::steady_clock::now();
        auto cov = cover::compute_coverage(scene, cs, nullptr);
        auto b = std::chrono::steady_clock::now();
        auto r = mold::build_mold(cov, scene, ms, cs.depth, nullptr);
        auto c = std::chrono::steady_clock::now();
        double ts = std::chrono::duration<double>(b - a).count(), tm = std::chrono::duration<double>(c - b).count();
        std::printf("%6.1fmm %10.1f %10.1f %10.1f %10.0f %12zu %12.4f\n", mm, ts, tm, ts + tm, peak_mb(),
                    r.mesh.indices.size() / 3, r.volume_m3);
        std::fflush(stdout);
    }
    return 0;
}
