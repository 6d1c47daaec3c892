// Survey (issue 9, item 2): does a settled layer of grains stay on a host
// slope flatter than its repose angle, and slide off a steeper one?
//
// A patch (0.2 m square) of grains of radius 5 mm, `layers` seeding cells
// thick, is seeded on a plane tilted by θ and settles for `seconds`; printed
// per θ and thickness: the fraction of grains that moved less than two radii
// downhill ("kept"), for the analytic plane and for an OpenVDB level set of a
// tilted box mesh at voxel r/2 (the generator's default: the host's SDF
// quality). Settings: the repose preset, damping 1/s, sleep 5 mm/s, 8
// iterations, 20 substeps a frame at 24 fps (the generator's defaults).
// Also printed per run: the seeds' worst overlap after relax_overlaps, the
// fastest grain in the first 10 substeps, and the downhill creep measured
// from 0.25 s on, after the loose seeded fill has compacted (a grain that
// drops by h moves h sin θ "downhill" without sliding).
// thickness=T1,T2,...: instead, the angle a layer holds against its depth
// (thick_layer below; seed_hold.h's face angle rests on it).
#include "../tests/plugin_grains/grain_scenes.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/host_collision.h"
#include "grains/pbd_solver.h"
#include "grains/repose.h"
#include "harness/harness.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace snowfx::plugin::grains;
using grains_test::SlabSdf;

SNOWFX_BENCHMARK("survey_plugin_grains_slope", Kind::survey,
                 "Does a settled layer of grains stay on a host slope flatter than its repose angle, and slide off a steeper one? (20-60 deg, plane and level set)",
                 {{"preset", "granular", "repose preset, or custom"},
                  {"seconds", "1", "settle time"},
                  {"iterations", "8", "solver iterations per substep"},
                  {"stacking", "0.3", "stacking"},
                  {"rolling", "", "rolling resistance (default: the preset's)"},
                  {"hosts", "both", "both: plane and level set; plane: the analytic plane only"},
                  {"solver", "gauss_seidel", "gauss_seidel or jacobi"},
                  {"thickness", "", "comma list of compacted layer thicknesses, radii: the thick-layer survey instead (plane host)"},
                  {"angles", "25,30,35,40", "thickness survey: comma list of slopes, deg"},
                  {"radius", "0.001", "thickness survey: grain radius, m"},
                  {"half", "30", "thickness survey: the patch's half side, radii"}});

namespace {

// A box 2 m x 0.5 m x 2 m whose top face is the tilted plane through the
// origin, as a closed triangle mesh.
void tilted_box(float deg, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    const float a = glm::radians(deg);
    const glm::vec3 n(std::sin(a), std::cos(a), 0), u(std::cos(a), -std::sin(a), 0), w(0, 0, 1);
    pos.clear();
    for (int i = 0; i < 8; ++i)
        pos.push_back(u * (i & 1 ? 1.0f : -1.0f) + n * (i & 2 ? 0.0f : -0.5f) + w * (i & 4 ? 1.0f : -1.0f));
    // Outward winding for corners (u, n, w) = bits (0, 1, 2).
    idx = {0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5, 0, 1, 4, 1, 5, 4,
           2, 6, 3, 3, 6, 7, 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6};
}

double kept_fraction(const std::shared_ptr<const HostSdf>& host, float deg, int layers, const SolverSettings& s,
                     float seconds, double* sleeping) {
    const float r = 0.005f, a = glm::radians(deg);
    const glm::vec3 n(std::sin(a), std::cos(a), 0), u(std::cos(a), -std::sin(a), 0);
    SlabSdf slab(n, u, float(layers) * kSeedSpacing * r + r, 0.1f);
    auto seeds = seed_grains(slab, glm::vec3(-0.2f), glm::vec3(0.2f), r, 7);
    GrainSolver solver(s, host);
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    const float overlap = solver.relax_overlaps(64, 8);
    const std::vector<glm::vec3> start = solver.positions();
    const float dt = 1.0f / 480;
    SubstepStats st;
    float kick = 0;  // the fastest grain in the first 10 substeps
    // Positions after the loose seeded layer has compacted (0.25 s): a
    // grain that drops straight down by h moves h sin θ downhill, which is
    // not sliding.
    std::vector<glm::vec3> compacted;
    const int compact_steps = int(0.25f / dt);
    for (int k = 0; k < int(seconds / dt); ++k) {
        st = solver.substep(dt);
        if (k < 10) kick = std::max(kick, st.max_speed);
        if (k + 1 == compact_steps) compacted = solver.positions();
    }
    if (compacted.empty()) compacted = solver.positions();
    size_t kept = 0, kept_after = 0;
    double down = 0, down_after = 0;
    for (size_t i = 0; i < solver.size(); ++i) {
        const float moved = glm::dot(solver.positions()[i] - start[i], u);
        const float crept = glm::dot(solver.positions()[i] - compacted[i], u);
        kept += moved < 2 * r, kept_after += crept < 2 * r;
        down += moved, down_after += crept;
    }
    *sleeping = double(st.sleeping) / double(solver.size());
    std::printf("    %4.1f deg, %d layer(s), %s: %zu grains, seed overlap %.3f, max speed in the first 10 substeps "
                "%.3f m/s, mean downhill displacement %.1f r (%.1f r after 0.25 s, %.1f %% kept from then)\n",
                deg, layers, dynamic_cast<const PlaneSdf*>(host.get()) ? "plane" : "level set", solver.size(), overlap,
                kick, down / double(solver.size()) / r, down_after / double(solver.size()) / r,
                100.0 * double(kept_after) / double(solver.size()));
    return double(kept) / double(solver.size());
}

std::vector<float> number_list(const std::string& text, const std::string& option) {
    std::vector<float> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        const float v = std::strtof(item.c_str(), &end);
        if (item.empty() || *end || !(v > 0)) throw snowfx::bench::Error("option " + option + ": expected a comma list of numbers > 0");
        out.push_back(v);
    }
    return out;
}

// Thick layers (option thickness): a patch 2 half x 2 half radii of a layer
// seeded loose so that, compacted to the generator's packing 0.55, it is
// `thickness` radii thick; on a plane tilted by deg. The patch's edges slump
// whatever the slope (a free face), so what is measured is the base of its
// centre: the grains within half / 3 of the patch's centre across the slope
// and within 3 r of the plane, and their downhill creep from 0.25 s (after
// the fill has compacted) to the end. A layer the slope holds keeps its base
// (the infinite-slope picture: a layer fails by sliding on a plane parallel
// to the slope, its base the most loaded, Nedderman 1992 §2); one that does
// not slides as a block.
void thick_layer(float deg, float thickness, float radius, float half, const SolverSettings& s, float seconds) {
    const float r = radius, a = glm::radians(deg);
    const glm::vec3 n(std::sin(a), std::cos(a), 0), u(std::cos(a), -std::sin(a), 0);
    const float loose = 2 + (thickness - 2) / compaction_factor(0.55f);  // seeded span, radii
    SlabSdf slab(n, u, loose * r, half * r);
    const float box = 2 * (half + loose) * r;
    auto seeds = seed_grains(slab, glm::vec3(-box), glm::vec3(box), r, 7);
    auto plane = std::make_shared<PlaneSdf>(n, 0.0f);
    GrainSolver solver(s, plane);
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    solver.relax_overlaps(64, 8);
    const float dt = 1.0f / 480;
    const int steps = int(seconds / dt), compact_steps = int(0.25f / dt);
    std::vector<glm::vec3> compacted;
    SubstepStats st;
    for (int k = 0; k < steps; ++k) {
        st = solver.substep(dt);
        if (k + 1 == compact_steps) compacted = solver.positions();
    }
    if (compacted.empty()) compacted = solver.positions();
    // The centre's base, and the centre's thickness after compaction (the
    // 95th percentile of its grains' tops above the plane).
    std::vector<float> creep, tops;
    const float centre = half / 3 * r;
    for (size_t i = 0; i < solver.size(); ++i) {
        const glm::vec3 c = compacted[i];
        if (std::abs(glm::dot(c, u)) > centre || std::abs(c.z) > centre) continue;
        tops.push_back(glm::dot(c, n) / r + 1);
        if (glm::dot(c, n) < 3 * r) creep.push_back(glm::dot(solver.positions()[i] - c, u) / r);
    }
    if (creep.empty() || tops.empty()) throw snowfx::bench::Error("thickness survey: no grain at the patch's centre");
    std::sort(creep.begin(), creep.end());
    std::sort(tops.begin(), tops.end());
    const size_t held = size_t(std::count_if(creep.begin(), creep.end(), [](float c) { return c < 2; }));
    std::printf("thickness %5.1f r (compacted centre %5.1f r), slope %4.1f deg: %zu grains, base of the centre %zu grains: "
                "creep median %.2f r, 90th percentile %.2f r, %.1f %% < 2 r; %.1f %% of all asleep\n",
                thickness, tops[tops.size() * 95 / 100], deg, solver.size(), creep.size(), creep[creep.size() / 2],
                creep[creep.size() * 9 / 10], 100.0 * double(held) / double(creep.size()),
                100.0 * double(st.sleeping) / double(solver.size()));
    std::fflush(stdout);
}

}  // namespace

int run(snowfx::bench::Run& b) {
    using snowfx::bench::Error;
    const std::string preset = b.text("preset");
    const float seconds = float(b.number("seconds"));
    if (b.text("hosts") != "both" && b.text("hosts") != "plane") throw Error("option hosts: expected both or plane");
    if (b.text("solver") != "gauss_seidel" && b.text("solver") != "jacobi")
        throw Error("option solver: expected gauss_seidel or jacobi");
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    SolverSettings s;
    s.damping = 1.0f, s.sleep_velocity = 0.005f;
    s.iterations = int(b.integer("iterations"));
    s.stacking = float(b.number("stacking"));
    if (preset != "custom") apply(repose_preset(preset), s);
    if (b.given("rolling")) s.rolling_resistance = float(b.number("rolling"));
    s.gauss_seidel = b.text("solver") == "gauss_seidel";
    std::printf("preset %s: mu_s %.2f mu_k %.2f mu_r %.2f cohesion %.2f, %d %s iterations, stacking %.2f; %.1f s settle\n",
                preset.c_str(), s.static_friction, s.kinetic_friction, s.rolling_resistance, s.cohesion, s.iterations,
                s.gauss_seidel ? "Gauss-Seidel" : "Jacobi", s.stacking, seconds);
    if (b.given("thickness")) {
        const auto thicknesses = number_list(b.text("thickness"), "thickness");
        const auto angles = number_list(b.text("angles"), "angles");
        const float radius = float(b.number("radius")), half = float(b.number("half"));
        if (!(radius > 0) || !(half >= 6)) throw Error("option radius: expected > 0; half: >= 6 radii");
        for (float t : thicknesses)
            for (float deg : angles) thick_layer(deg, t, radius, half, s, seconds);
        return 0;
    }
    const bool level_sets = b.text("hosts") == "both";
    for (float deg : {20.0f, 30.0f, 40.0f, 50.0f, 60.0f}) {
        std::vector<glm::vec3> pos;
        std::vector<uint32_t> idx;
        tilted_box(deg, pos, idx);
        const float a = glm::radians(deg);
        auto plane = std::make_shared<PlaneSdf>(glm::vec3(std::sin(a), std::cos(a), 0), 0.0f);
        auto level_set = std::make_shared<LevelSetSdf>(pos, idx, 0.0025f, 6.0f);
        for (int layers : {1, 4}) {
            double sp, sl = 0;
            const double kp = kept_fraction(plane, deg, layers, s, seconds, &sp);
            const double kl = level_sets ? kept_fraction(level_set, deg, layers, s, seconds, &sl) : 0.0;
            std::printf("slope %4.1f deg, %d layer(s): kept %5.1f %% (plane, %5.1f %% asleep)", deg, layers, 100 * kp,
                        100 * sp);
            if (level_sets) std::printf(", %5.1f %% (level set, %5.1f %% asleep)", 100 * kl, 100 * sl);
            std::printf("\n");
            std::fflush(stdout);
        }
    }
    return 0;
}
