// Benchmark (issue 5): angle-of-repose stability on the scanned meshes of
// scenes/dragon.json and scenes/bunny.json (same transforms and cover
// parameters): time of each cover stage, the deepest vertical snow depth,
// mass bookkeeping, and the edges where slid snow stands steeper than repose.
//
//   bench_plugin_cover_settle [dragon|bunny ...]   (default: both)
//
// Vertical depth is thickness / cos(tilt) on faces that can hold snow (tilt
// below repose - 5 deg), where slid snow comes to rest.
// Needs assets/ (run scripts/fetch-assets.sh).
#include "core/mesh.h"
#include "scan_input.h"
#include "cover/coverage.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace snowfx::plugin;
using snowfx::bench::read_ascii_ply;
using snowfx::bench::seconds_since;

namespace {

InputMesh ground_plane(float size) {
    InputMesh m;
    m.name = "ground";
    m.positions = {{-size / 2, 0, -size / 2}, {size / 2, 0, -size / 2}, {-size / 2, 0, size / 2}, {size / 2, 0, size / 2}};
    m.indices = {0, 2, 1, 1, 2, 3};
    m.flags = SNOWFX_MESH_OCCLUDER;
    m.normals = core::vertex_normals(m.positions, m.indices);
    return m;
}

// The stable state, per edge between holding vertices (as in
// tests/plugin_cover/test_settle_scan.cpp): slid snow standing above a
// neighbour's top by more than tan(repose) * distance (+0.5 %), beyond the
// settler's smallest move. Returns the number of such edges; `worst` the
// largest excess (m).
size_t unstable_edges(const cover::CoveredSurface& c, double repose, double spacing, double& worst) {
    const double cos_hold = std::cos(glm::radians(repose - 5)), s = std::tan(glm::radians(repose));
    auto top = [&](uint32_t v) { return c.positions[v].y + c.thickness[v] / c.support[v].y; };
    size_t bad = 0;
    worst = 0;
    for (size_t f = 0; f + 2 < c.indices.size(); f += 3)
        for (int e = 0; e < 6; ++e) {  // both directions of the triangle's three edges
            const uint32_t v = c.indices[f + e % 3], w = c.indices[f + (e % 3 + (e < 3 ? 1 : 2)) % 3];
            if (c.support[v].y < cos_hold || c.support[w].y < cos_hold || !(c.thickness[v] > c.deposit[v])) continue;
            const double loose = (c.thickness[v] - c.deposit[v]) / c.support[v].y;
            const glm::vec3 d = c.positions[w] - c.positions[v];
            const double excess = std::min(loose, top(v) - top(w) - s * std::hypot(d.x, d.z) * 1.005);
            const double a_v = c.area[v] * c.support[v].y, a_w = c.area[w] * c.support[w].y;
            const double tolerance = 1e-3 * spacing * spacing * spacing * (1 / a_v + 1 / a_w);
            worst = std::max(worst, excess);
            bad += excess > tolerance;
        }
    return bad;
}

int run(const std::string& which) {
    const bool dragon = which == "dragon";
    const std::string path = std::string(SNOWFX_ASSETS_DIR) +
                             (dragon ? "/stanford-dragon/dragon_vrip.ply" : "/bunny/bunny.ply");
    InputMesh m;
    if (!read_ascii_ply(path, m.positions, m.indices)) {
        std::fprintf(stderr, "bench_plugin_cover_settle: cannot read %s: run scripts/fetch-assets.sh\n", path.c_str());
        return 1;
    }
    // The transforms of scenes/dragon.json and scenes/bunny.json.
    const float scale = dragon ? 10.0f : 0.1f;
    const glm::vec3 translate = dragon ? glm::vec3(0.06f, -0.52f, 0.04f) : glm::vec3(0, -0.005f, 0);
    for (auto& p : m.positions) p = p * scale + translate;
    m.name = which;
    m.flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    m.normals = core::vertex_normals(m.positions, m.indices);
    std::vector<InputMesh> scene = {std::move(m), ground_plane(14)};

    cover::CoverSettings s;
    s.depth = 0.04;
    s.sample_spacing = dragon ? 0.012 : 0.01;
    s.rays = 24;
    s.spread_deg = 8;
    for (bool stability : {false, true}) {
        s.stability = stability;
        auto t0 = std::chrono::steady_clock::now();
        auto cov = cover::compute_coverage(scene, s, nullptr);
        const double total_s = seconds_since(t0);
        const auto& c = cov.surfaces.at(0);
        const double cos_hold = std::cos(glm::radians(s.repose_deg - 5));
        double deepest = 0, deepest_thick = 0;
        size_t at = 0, over5 = 0;
        for (size_t v = 0; v < c.positions.size(); ++v) {
            deepest_thick = std::max(deepest_thick, c.thickness[v]);
            if (c.support[v].y < cos_hold) continue;
            const double d = c.thickness[v] / c.support[v].y;
            over5 += d > 5 * s.depth;
            if (d > deepest) deepest = d, at = v;
        }
        double worst = 0;
        const size_t steep = unstable_edges(c, s.repose_deg, cov.sample_spacing, worst);
        const double err = cov.mass_deposited_kg - cov.mass_retained_kg - cov.mass_lost_kg;
        std::printf("%s stability %-3s: %zu samples, %.1f s (deploy incl.), max vertical depth %.3f m at (%.3f %.3f %.3f), "
                    "max thickness %.3f m, %zu holding vertices deeper than 5 h0; deposited %.4f kg, retained %.4f, "
                    "lost %.4f, imbalance %.2e relative; %zu holding edges with slid snow above the repose line (largest excess %.4f m)\n",
                    which.c_str(), stability ? "on" : "off", c.positions.size(), total_s, deepest, c.positions[at].x,
                    c.positions[at].y, c.positions[at].z, deepest_thick, over5, cov.mass_deposited_kg,
                    cov.mass_retained_kg, cov.mass_lost_kg, err / cov.mass_deposited_kg, steep, worst);
        std::fflush(stdout);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> which;
    for (int i = 1; i < argc; ++i) which.push_back(argv[i]);
    if (which.empty()) which = {"bunny", "dragon"};
    int rc = 0;
    for (const auto& w : which) rc |= run(w);
    return rc;
}
