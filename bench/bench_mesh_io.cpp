// Mesh import speed: the full-resolution Stanford Dragon (871,414 triangles,
// 34 MB ASCII PLY), target <= 2 s. Prints each of 3 runs and the best, plus
// binary PLY export / import of the same mesh for comparison.
#include "scene/mesh_io.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
    std::string path = argc > 1 ? argv[1] : std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply";
    if (!std::filesystem::exists(path)) {
        std::fprintf(stderr, "bench_mesh_io: %s is missing: run scripts/fetch-assets.sh (fetches the Stanford scans)\n",
                     path.c_str());
        return 1;
    }
    double best = 1e9;
    snowfx::TriangleMesh m;
    for (int run = 0; run < 3; ++run) {
        auto t0 = Clock::now();
        m = snowfx::read_mesh(path);
        double s = std::chrono::duration<double>(Clock::now() - t0).count();
        best = std::min(best, s);
        std::printf("import %s: %zu vertices, %zu triangles in %.3f s\n", path.c_str(), m.positions.size(),
                    m.triangle_count(), s);
    }
    std::printf("dragon ASCII PLY import, best of 3: %.3f s (target <= 2 s)\n", best);
    std::string tmp = (std::filesystem::temp_directory_path() / "bench_mesh_io_dragon.ply").string();
    auto t0 = Clock::now();
    snowfx::write_mesh(m, tmp);
    double w = std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    snowfx::TriangleMesh b = snowfx::read_mesh(tmp);
    double r = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("binary PLY export %.3f s, import %.3f s (%zu triangles)\n", w, r, b.triangle_count());
    std::filesystem::remove(tmp);
    return 0;
}
