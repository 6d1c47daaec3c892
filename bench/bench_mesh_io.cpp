// Mesh import speed: the full-resolution Stanford Dragon (871,414 triangles,
// 34 MB ASCII PLY), target <= 2 s. Prints each of 3 runs and the best, plus
// binary PLY export / import of the same mesh for comparison.
#include "harness/harness.h"
#include "scene/mesh_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

SNOWFX_BENCHMARK("bench_mesh_io", Kind::speed,
                 "Import of the Stanford Dragon's 34 MB ASCII PLY (target <= 2 s), best of 3; binary PLY export and import.",
                 {{"mesh", "<assets>/stanford-dragon/dragon_vrip.ply", "the mesh to import"}});

int run(snowfx::bench::Run& b) {
    using namespace snowfx::bench;
    const std::string path = b.input(b.text("mesh"), "run scripts/fetch-assets.sh (fetches the Stanford scans)");
    snowfx::TriangleMesh m;
    const std::vector<double> s = time_repeats(3, [&] { m = snowfx::read_mesh(path); });
    for (double t : s)
        std::printf("import %s: %zu vertices, %zu triangles in %.3f s\n", path.c_str(), m.positions.size(),
                    m.triangle_count(), t);
    b.figure("ASCII PLY import, best of 3 (target <= 2 s)", *std::min_element(s.begin(), s.end()), "s");
    const std::string tmp = (std::filesystem::temp_directory_path() / "bench_mesh_io_dragon.ply").string();
    auto t0 = Clock::now();
    snowfx::write_mesh(m, tmp);
    b.figure("binary PLY export", seconds_since(t0), "s");
    t0 = Clock::now();
    const snowfx::TriangleMesh back = snowfx::read_mesh(tmp);
    b.figure("binary PLY import", seconds_since(t0), "s");
    std::filesystem::remove(tmp);
    if (back.triangle_count() != m.triangle_count()) throw Error("the binary PLY did not read back whole");
    return 0;
}
