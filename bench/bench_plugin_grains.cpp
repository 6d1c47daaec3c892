// Grain solver figures (issue 9): grains per second per substep at 100k and
// 1M grains on 2 cores; time to settle snow grains on the dragon; peak memory.
//
//   bench_plugin_grains [grain_radius_m=0.004] [max_sim_s=1.5] [png_dir=.]
//
// The dragon's "mold" here is a shell of the dragon itself (the mold area's
// mesh was not available to this bench): the region within 3 cm above the
// upward-facing surface (normal.y > 0.3) of the dragon scaled to 1 m, so
// grains rest on the back, head and tail, and those on steep flanks slide
// off. A PNG splat of the settled grains (seen from the side and from above)
// is written to png_dir.
#include "../tests/plugin_grains/splat_png.h"
#include "grains/grain_seeding.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"

#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

using namespace snowfx::grains;
using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

static double peak_rss_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

// ASCII PLY: vertex x y z (first three properties), faces as index lists.
static bool read_ply(const std::string& path, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    size_t nv = 0, nf = 0;
    int vprops = 0;
    bool in_vertex = false;
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream s(line);
        std::string a, b;
        s >> a >> b;
        if (a == "element") {
            in_vertex = b == "vertex";
            (b == "vertex" ? nv : nf) = std::stoul(line.substr(line.rfind(' ') + 1));
        } else if (a == "property" && in_vertex) {
            ++vprops;
        }
    }
    pos.resize(nv);
    for (size_t i = 0; i < nv && std::getline(in, line); ++i) {
        std::istringstream s(line);
        s >> pos[i].x >> pos[i].y >> pos[i].z;
    }
    for (size_t i = 0; i < nf && std::getline(in, line); ++i) {
        std::istringstream s(line);
        int n = 0;
        s >> n;
        std::vector<uint32_t> f(size_t(std::max(n, 0)));
        for (auto& v : f) s >> v;
        for (int k = 1; k + 1 < n; ++k) idx.insert(idx.end(), {f[0], f[size_t(k)], f[size_t(k + 1)]});
    }
    (void)vprops;
    return !pos.empty() && !idx.empty();
}

// The snow region: within `thickness` above the host where it faces up.
class UpperShell final : public HostSdf {
public:
    UpperShell(const HostSdf& host, float thickness) : host_(host), t_(thickness) {}
    float distance(const glm::vec3& p) const override {
        float d = host_.distance(p);
        if (host_.normal(p).y < 0.3f) return std::max(d, 1.0f);
        return std::max(d - t_, -d);
    }
    glm::vec3 normal(const glm::vec3& p) const override { return host_.normal(p); }
private:
    const HostSdf& host_;
    float t_;
};

// Grains per second per substep: a settled-density block of n grains on the
// ground (the seeding lattice in a box), a few substeps timed.
static void throughput(size_t target, int substeps) {
    const float r = 0.005f;
    const float side = std::cbrt(float(target)) * kSeedSpacing * r;
    BoxSdf block({0, side / 2 + r, 0}, glm::vec3(side / 2 + r));
    auto seeds = seed_grains(block, glm::vec3(-side), glm::vec3(side * 1.5f), r, 1);
    SolverSettings s;
    s.damping = 1.0f;
    s.sleep_velocity = 0.005f;
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    solver.reserve(seeds.size());
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    solver.substep(1.0f / 480);  // warm-up (allocations)
    auto t0 = Clock::now();
    for (int k = 0; k < substeps; ++k) solver.substep(1.0f / 480);
    double sec = seconds_since(t0) / substeps;
    std::printf("throughput: %zu grains, %d iterations: %.3f s per substep = %.3g grains/s per substep\n",
                solver.size(), s.iterations, sec, double(solver.size()) / sec);
}

int main(int argc, char** argv) {
    const float radius = argc > 1 ? std::atof(argv[1]) : 0.004f;
    const double max_sim = argc > 2 ? std::atof(argv[2]) : 1.5;
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    std::printf("threads: 2\n");

    throughput(100'000, 10);
    throughput(1'000'000, 3);
    std::printf("peak RSS after throughput runs: %.0f MB\n", peak_rss_mb());

    const std::string ply = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip_res2.ply";
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    if (!read_ply(ply, pos, idx)) {
        std::fprintf(stderr, "error: cannot read %s (run scripts/fetch-assets.sh)\n", ply.c_str());
        return 1;
    }
    // Scale to 1 m long, standing on y = 0.
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& p : pos) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float scale = 1.0f / (hi.x - lo.x);
    for (auto& p : pos) p = (p - glm::vec3((lo.x + hi.x) / 2, lo.y, (lo.z + hi.z) / 2)) * scale;
    auto t0 = Clock::now();
    auto dragon = std::make_shared<LevelSetSdf>(pos, idx, 0.002f, 6.0f);
    std::printf("dragon: %zu triangles, level set (voxel 2 mm) in %.2f s\n", idx.size() / 3, seconds_since(t0));
    glm::vec3 blo, bhi;
    dragon->bounds(blo, bhi);
    UpperShell shell(*dragon, 0.03f);
    t0 = Clock::now();
    auto seeds = seed_grains(shell, blo, bhi, radius, 1);
    std::printf("seeding: %zu grains of radius %.2f mm in %.2f s\n", seeds.size(), radius * 1e3, seconds_since(t0));

    SolverSettings s;
    s.static_friction = 0.7f, s.kinetic_friction = 0.6f;
    s.damping = 1.0f;
    s.sleep_velocity = 0.005f;
    GrainSolver solver(s, dragon);
    solver.reserve(seeds.size());
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    const int substeps_per_frame = 20;
    const float dt = 1.0f / (24.0f * substeps_per_frame);
    t0 = Clock::now();
    double settled = -1, sim = 0;
    size_t lost = 0, substeps = 0;
    SubstepStats st;
    while (sim < max_sim) {
        for (int k = 0; k < substeps_per_frame; ++k, ++substeps) st = solver.substep(dt);
        sim += substeps_per_frame * dt;
        lost += solver.remove_below(blo.y - 4 * radius);
        std::printf("  t %.3f s: max speed %.3f m/s, sleeping %.1f %%, wall %.1f s\n", sim, st.max_speed,
                    100.0 * double(st.sleeping) / double(std::max<size_t>(1, solver.size())), seconds_since(t0));
        std::fflush(stdout);
        if (st.max_speed < 2 * s.sleep_velocity) {
            settled = sim;
            break;
        }
    }
    double wall = seconds_since(t0);
    std::printf("dragon settle: %zu grains (%zu fell off), simulated %.3f s (%s), %zu substeps, wall %.1f s, "
                "%.3g grains/s per substep\n",
                solver.size(), lost, sim, settled > 0 ? "settled" : "not settled: max speed above 2x sleep threshold",
                substeps, wall, double(seeds.size()) * double(substeps) / wall);
    std::printf("extrapolated to 1M grains (linear in grains): %.0f s wall for the same simulated time\n",
                wall * 1e6 / double(seeds.size()));
    std::printf("peak RSS: %.0f MB\n", peak_rss_mb());

    const std::string out = std::string(argc > 3 ? argv[3] : ".");
    grains_test::splat_grains(out + "/dragon_grains_side.png", solver.positions(), solver.radii(), 2, 1024);
    grains_test::splat_grains(out + "/dragon_grains_top.png", solver.positions(), solver.radii(), 1, 1024);
    std::printf("wrote %s/dragon_grains_{side,top}.png\n", out.c_str());
    return 0;
}
