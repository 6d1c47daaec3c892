// Grain solver figures (issue 9): grains per second per substep at 100k and
// 1M grains on 2 cores; time to settle the dragon's mold at a grain radius
// giving ~1M grains; peak memory.
//
// checkpoint=FILE: the ~1M settle saves its state to FILE after every frame
// and, when FILE exists, resumes from it: a settle longer than one sitting is
// measured in segments, bit-identically, wall and CPU seconds summed; no
// extrapolation run then.
//
// The dragon (dragon_vrip_res2.ply, scaled to 1 m long, standing on y = 0)
// is covered (cover::compute_coverage, 3 cm of snow; with the cover's
// angle-of-repose stability unless stability=0, when the grains do all the
// sliding) and molded
// (mold::build_mold); the grain radius is chosen so that the mold's volume
// holds target_grains at the seeding lattice's packing fraction. The grains
// settle on the dragon (mold::host_sdf) until every grain is slower than 2x
// the sleep threshold, or max_wall_s has passed: then the settle time is
// extrapolated from a run at twice the radius (1/8 of the grains, same
// geometry), whose settled simulated time is scaled by the 1M run's
// measured wall time per simulated second. PNG splats of the settled grains
// (side and top) are written to png_dir.
#include "../tests/plugin_grains/splat_png.h"
#include "grain_checkpoint.h"
#include "grain_settle_report.h"
#include "grains/grain_count.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/host_collision.h"
#include "grains/mold_region.h"
#include "grains/pbd_solver.h"
#include "grains/grains_generator.h"
#include "grains/repose.h"
#include "grains/seed_hold.h"
#include "mold/mold.h"
#include "scan_input.h"
#include "snowfx/common/constants.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

using namespace snowfx::plugin::grains;
using namespace snowfx::bench;

SNOWFX_BENCHMARK("bench_plugin_grains", Kind::speed,
                 "Grain solver: grains per second per substep at 100k and 1M grains on 2 cores; time and peak memory to settle the dragon's mold at ~1M grains (target <= 10 min).",
                 {{"target_grains", "1000000", "grains the dragon's mold is filled with (sets the radius)"},
                  {"max_wall", "600", "wall-time cap of the dragon settle, s"},
                  {"png_dir", ".", "folder of the settled grains' side and top splats"},
                  {"stability", "on", "the cover's stability pass"},
                  {"cover_repose", "", "the cover's angle of repose, deg (default: as the generator, cover_angle)"},
                  {"cover_angle", "hold", "the cover's angle unless cover_repose: hold (the face angle the grains hold + 5 deg, the generator's) or pile (the preset's angle of repose, main before)"},
                  {"radius", "made", "made: the radius whose grains made (after the hold rule) number target_grains (grain_count.h); volume: the mold's volume holds target_grains seeds (main before)"},
                  {"throughput", "on", "the throughput figures first"},
                  {"throughput_1m", "on", "throughput at 1M grains too (off: 100k only)"},
                  {"settle", "on", "the dragon settle (off: throughput only)"},
                  {"trace", "off", "print the fastest grain every frame"},
                  {"start", "rest", "rest: the generator's start (grain_start.h: compacted, the buried grains asleep); loose: the jittered fill as seeded (main before)"},
                  {"packing", "0.55", "start=rest: the packing fraction the fill is compacted to"},
                  {"buried_depth", "3", "start=rest: radii under the column's top a grain starts asleep"},
                  {"buried_slope", "30", "start=rest: the steepest floor, deg, a grain starts asleep on"},
                  {"heights", "", "a file for the settled surface: per 8 mm x-z cell the highest grain top"},
                  {"profile", "off", "start=rest: per slope of the seed's floor and depth, awake substeps, first sleep, moved, fell off; wall per active grain"},
                  {"hold", "on", "start=rest: seed only where the preset holds (seed_hold.h; off: every seed, main before; with profile, the fate of the seeds the rule would drop)"},
                  {"hold_face", "kinetic", "start=rest: the rule's face angle: kinetic (atan of the kinetic friction, the generator's) or pile (the preset's angle of repose, main before)"},
                  {"credit", "on", "start=rest: the grains above the buried ones on faces that hold start with a full sleep clock"},
                  {"motion", "off", "print how many grains move (per substep early on, per frame later)"},
                  {"solver", "gauss_seidel", "gauss_seidel or jacobi"},
                  {"iterations", "", "solver iterations per substep (default: the solver's)"},
                  {"checkpoint", "", "a settle's state file: saved every frame, resumed when it exists"}});

namespace {
// The solver choice and iteration count (options solver, iterations).
bool g_gauss_seidel = true;
int g_iterations = 0;
bool g_motion = false;  // option motion
bool g_profile = false; // option profile
bool g_credit = true;   // option credit
bool g_hold = true;     // option hold
bool g_hold_pile = false;  // option hold_face pile
bool g_rest = false;     // option start=rest
float g_packing = 0.55f; // option packing
std::string g_heights;   // option heights
}  // namespace

static void bench_solver(SolverSettings& s) {
    s.gauss_seidel = g_gauss_seidel;
    if (g_iterations > 0) s.iterations = g_iterations;
}


// A settle's counters (summed over its segments; relax_wall, the seeds'
// relaxation, is not in wall) and how it ended.
struct Settle : snowfx::bench::SettleCounters {
    double settled = -1, sleeping = 0;
    size_t half_asleep = 0;  // option motion: substeps until half the grains first slept (0: not yet)
};

// start=rest: the grains that start asleep are this deep under their
// column's top (radii), on floors no steeper than this (rad).
float g_buried_depth = kBuriedDepth, g_buried_slope = kBuriedSlope;
bool keep_heights_written = false;

// Seeds the mold with grains of `radius` and settles them on the host.
static Settle settle(const HostSdf& region, const glm::vec3& lo, const glm::vec3& hi,
                     const std::shared_ptr<const LevelSetSdf>& host, float radius, double max_wall,
                     GrainSolver** keep = nullptr, bool trace = false, const std::string& checkpoint = "",
                     const HostSdf* slope_host = nullptr) {
    auto t0 = Clock::now();
    glm::vec3 hlo, hhi;
    host->bounds(hlo, hhi);
    const glm::vec3 keep_lo = hlo - 4 * radius, keep_hi(hhi.x + 4 * radius, 1e30f, hhi.z + 4 * radius);
    SolverSettings s = default_settings();  // the generator's (repose preset kDefaultRepose)
    bench_solver(s);
    auto* solver = new GrainSolver(s, host);
    Settle out;
    snowfx::bench::SettleCounters& c = out;  // this and earlier segments
    // Each grain's seed (a fresh run only): where the fallen ones came from.
    std::vector<glm::vec3> seed_at, fallen_from;
    std::vector<uint32_t> origin;
    // Option profile, per seed: the floor's slope bin (5 deg; 18: not the
    // host), depth class (0: < 1 r, 1: 1-3 r, 2: >= 3 r under the compacted
    // top), started asleep, awake substeps, first substep asleep, fell off.
    std::vector<int> p_bin, p_depth, p_first;
    std::vector<uint32_t> p_awake;
    std::vector<uint8_t> p_start, p_fell, p_unheld;
    std::vector<glm::vec3> p_x0;
    double p_active_sum = 0;
    if (!checkpoint.empty() && std::filesystem::exists(checkpoint)) {
        GrainState state;
        const std::string err = snowfx::bench::read_checkpoint(checkpoint, state, c);
        if (err.empty() && c.radius != radius) {
            throw Error(checkpoint + ": grain radius " + std::to_string(c.radius) + " m, this run's is " +
                        std::to_string(radius) + " m (another target?)");
        }
        if (!err.empty()) {
            throw Error("checkpoint: " + err);
        }
        solver->restore(std::move(state));
        std::printf("  resuming %s: segment %llu, t %.3f s simulated, %llu substeps, %zu grains left, %.1f s wall "
                    "and %.1f CPU s so far\n",
                    checkpoint.c_str(), (unsigned long long)c.segments + 1, c.simulated,
                    (unsigned long long)c.substeps, solver->size(), c.wall, c.cpu);
    } else {
        auto seeds = seed_grains(region, lo, hi, radius, 1);
        std::vector<SeedColumn> columns;
        std::vector<uint8_t> unheld;  // hold=off: the seeds the rule would drop
        if (g_rest) {
            columns = compact_seeds(region, host.get(), seeds, g_packing);
            const ReposePreset& preset = repose_preset(kDefaultRepose);
            const float pile = glm::radians(preset.angle_deg);
            const HoldAngles angles = g_hold_pile ? HoldAngles{pile, pile} : hold_angles(pile, preset.kinetic_friction);
            std::printf("  hold: faces up to %.1f deg, wedges at %.1f deg\n", glm::degrees(angles.face),
                        glm::degrees(angles.wedge));
            const SeedHold hold = hold_seeds(columns, seeds, g_packing, angles);
            std::printf("  hold: %zu of %zu seeds (%.1f %%, %.3g m^3 of grains) stand where the preset cannot hold "
                        "them%s\n",
                        hold.dropped, seeds.size(), 100.0 * double(hold.dropped) / double(std::max<size_t>(1, seeds.size())),
                        hold.dropped_m3, g_hold ? ": not seeded" : " (hold=off: seeded)");
            if (g_hold) drop_unheld(hold, seeds, columns);
            else for (uint8_t h : hold.held) unheld.push_back(!h);
        }
        std::printf("  seeding: %zu grains of radius %.3f mm in %.2f s\n", seeds.size(), radius * 1e3,
                    seconds_since(t0));
        solver->reserve(seeds.size());
        for (auto& g : seeds) solver->add_grain(glm::vec3(g), g.w);
        for (auto& g : seeds) seed_at.push_back(glm::vec3(g));  // (compacted with start=rest)
        origin.resize(seeds.size());
        for (size_t i = 0; i < origin.size(); ++i) origin[i] = uint32_t(i);
        t0 = Clock::now();
        const float overlap = solver->relax_overlaps(64, 8);
        if (g_rest) {  // the buried grains start asleep
            const StartAtRest start = start_at_rest(*solver, columns, g_packing, g_buried_depth, g_buried_slope, g_credit);
            const size_t n = start.asleep;
            std::printf("  start at rest: %zu grains above them on faces that hold start with a full sleep clock\n",
                        start.credited);
            if (g_profile) {
                const auto& xs = solver->positions();
                const size_t n0 = xs.size();
                p_bin.resize(n0), p_depth.resize(n0), p_first.assign(n0, -1), p_awake.assign(n0, 0);
                p_start.assign(solver->asleep().begin(), solver->asleep().end()), p_fell.assign(n0, 0);
                p_x0 = xs;
                p_unheld = unheld;
                for (size_t i = 0; i < n0; ++i) {
                    const SeedColumn& c = columns[i];
                    const float deg = glm::degrees(c.floor_slope);
                    p_bin[i] = !c.closed || deg > 90.5f ? 18 : std::min(17, int(deg / 5));
                    const float depth = (compacted_top(c, radius, g_packing) - xs[i].y) / radius;
                    p_depth[i] = depth < 1 ? 0 : depth < 3 ? 1 : 2;
                }
            }
            std::printf("  start at rest: compacted to packing %.2f, %zu grains (%.1f %%) start asleep\n", g_packing, n,
                        100.0 * double(n) / double(solver->size()));
        }
        c.relax_wall = seconds_since(t0);
        c.grains = seeds.size();
        c.radius = radius;
        std::printf("  relaxing the seeds: worst overlap left %.3f of the contact distance, %.1f s\n", overlap,
                    c.relax_wall);
    }
    ++c.segments;
    const int substeps_per_frame = 20;
    const float dt = 1.0f / (24.0f * substeps_per_frame);
    t0 = Clock::now();
    const double wall0 = c.wall, cpu_start = process_cpu_seconds(), cpu0 = c.cpu;
    double p_last_wall = wall0;  // option profile: the wall at the last frame's end
    SubstepStats st;
    std::vector<glm::vec3> before;
    while (seconds_since(t0) < max_wall) {
        for (int k = 0; k < substeps_per_frame; ++k, ++c.substeps) {
            if (g_motion) before = solver->positions();
            st = solver->substep(dt);
            if (g_profile && !p_bin.empty()) {
                p_active_sum += double(st.active);
                for (size_t i = 0; i < solver->size(); ++i) {
                    const uint32_t o = origin[i];
                    if (!solver->asleep()[i]) ++p_awake[o];
                    else if (p_first[o] < 0) p_first[o] = int(c.substeps);
                }
            }
            if (g_motion) print_motion(*solver, before, c.substeps, radius, st, out.half_asleep, seconds_since(t0));
        }
        c.simulated += substeps_per_frame * dt;
        if (!origin.empty()) {  // remove_outside's test, to follow the seeds
            size_t k = 0;
            for (size_t i = 0; i < solver->size(); ++i) {
                const glm::vec3 p = solver->positions()[i];
                if (glm::any(glm::lessThan(p, keep_lo)) || glm::any(glm::greaterThan(p, keep_hi)))
                {
                    fallen_from.push_back(seed_at[origin[i]]);
                    if (!p_fell.empty()) p_fell[origin[i]] = 1;
                }
                else
                    origin[k++] = origin[i];
            }
            origin.resize(k);
        }
        c.lost += solver->remove_outside(keep_lo, keep_hi);
        c.wall = wall0 + seconds_since(t0);
        c.cpu = cpu0 + process_cpu_seconds() - cpu_start;
        out.sleeping = double(st.sleeping) / double(std::max<size_t>(1, solver->size()));
        if (g_profile) {
            std::printf("      frame wall %.3f s, %.2f us per active grain-substep\n", c.wall - p_last_wall,
                        1e6 * (c.wall - p_last_wall) / std::max(1.0, p_active_sum));
            p_last_wall = c.wall, p_active_sum = 0;
        }
        std::printf("    t %.3f s: max speed %.3f m/s, sleeping %.1f %%, active %zu (woken %zu) in the last substep, "
                    "wall %.1f s\n",
                    c.simulated, st.max_speed, 100.0 * out.sleeping, st.active, st.woken, c.wall);
        if (!checkpoint.empty()) {
            const std::string err = snowfx::bench::write_checkpoint(checkpoint, solver->state(), c);
            if (!err.empty()) {
                throw Error("checkpoint: " + err);
            }
        }
        if (trace) {  // the fastest grain: where it is and what holds it
            const auto& v = solver->velocities();
            size_t f = 0;
            for (size_t i = 1; i < v.size(); ++i)
                if (glm::dot(v[i], v[i]) > glm::dot(v[f], v[f])) f = i;
            const glm::vec3 p = solver->positions()[f];
            size_t near = 0, asleep = 0;
            for (size_t i = 0; i < v.size(); ++i)
                if (i != f && glm::length(solver->positions()[i] - p) < 2.2f * radius)
                    ++near, asleep += solver->asleep()[i];
            std::printf("      fastest grain %zu at (%.4f %.4f %.4f), v (%.3f %.3f %.3f), host distance %.2f r, "
                        "%zu grains within 2.2 r (%zu asleep)\n",
                        f, p.x, p.y, p.z, v[f].x, v[f].y, v[f].z, host->distance(p) / radius, near, asleep);
        }
        std::fflush(stdout);
        if (out.sleeping >= 0.99) {
            out.settled = c.simulated;
            break;
        }
    }
    std::printf("  %zu grains (%zu fell off), simulated %.3f s in %zu substeps, wall %.1f s, CPU %.1f s (+ %.1f s "
                "relaxing; %zu segment%s): %s\n",
                out.grains, out.lost, out.simulated, out.substeps, out.wall, out.cpu, out.relax_wall, out.segments,
                out.segments == 1 ? "" : "s", out.settled > 0 ? "settled (>= 99 % asleep)" : "not settled");
    if (g_profile && !p_bin.empty()) {
        // Per (slope bin, depth class): seeds, started asleep, share of all
        // awake grain-substeps, median first substep asleep of those that
        // started awake, held (end < 0.5 r from the start, not fallen), fell off.
        std::vector<glm::vec3> end_x(p_bin.size(), glm::vec3(1e30f));
        for (size_t i = 0; i < solver->size(); ++i) end_x[origin[i]] = solver->positions()[i];
        double total_awake = 0;
        for (uint32_t a : p_awake) total_awake += a;
        std::printf("  profile (slope of the floor x depth under the top): seeds, start asleep, awake grain-substeps share,"
                    " median first sleep (started awake), held < 0.5 r, moved > 2 r, fell off\n");
        const char* dn[3] = {"< 1 r", "1-3 r", ">= 3 r"};
        for (int b = 0; b < 19; ++b)
            for (int d = 0; d < 3; ++d) {
                size_t n = 0, st0 = 0, held = 0, moved = 0, fell = 0;
                double aw = 0;
                std::vector<int> firsts;
                for (size_t s = 0; s < p_bin.size(); ++s) {
                    if (p_bin[s] != b || p_depth[s] != d) continue;
                    ++n, st0 += p_start[s], aw += p_awake[s], fell += p_fell[s];
                    if (!p_start[s]) firsts.push_back(p_first[s] < 0 ? 1 << 30 : p_first[s]);
                    if (!p_fell[s] && end_x[s].x < 1e29f) {
                        const float m = glm::length(end_x[s] - p_x0[s]) / radius;
                        held += m < 0.5f, moved += m > 2.0f;
                    }
                }
                if (!n) continue;
                std::sort(firsts.begin(), firsts.end());
                const int med = firsts.empty() ? -1 : firsts[firsts.size() / 2];
                std::printf("    %s %6s: %6zu seeds, asleep %5.1f %%, awake share %5.1f %%, first sleep %4d, held %5.1f %%,"
                            " moved %5.1f %%, fell %5.1f %%\n",
                            b == 18 ? "air/overhang" : (std::to_string(5 * b) + "-" + std::to_string(5 * b + 5) + " deg").c_str(),
                            dn[d], n, 100.0 * st0 / n, 100.0 * aw / std::max(1.0, total_awake), med,
                            100.0 * held / n, 100.0 * moved / n, 100.0 * fell / n);
            }
    }
    if (g_profile && !p_unheld.empty()) {
        // hold=off: what main's settle did with the seeds the rule drops, against the others.
        std::vector<glm::vec3> end_x(p_bin.size(), glm::vec3(1e30f));
        for (size_t i = 0; i < solver->size(); ++i) end_x[origin[i]] = solver->positions()[i];
        double total_awake = 0;
        for (uint32_t a : p_awake) total_awake += a;
        for (int u = 1; u >= 0; --u) {
            size_t n = 0, held = 0, moved = 0, fell = 0;
            double aw = 0;
            for (size_t k = 0; k < p_unheld.size(); ++k) {
                if (p_unheld[k] != u) continue;
                ++n, aw += p_awake[k], fell += p_fell[k];
                if (!p_fell[k] && end_x[k].x < 1e29f) {
                    const float m = glm::length(end_x[k] - p_x0[k]) / radius;
                    held += m < 0.5f, moved += m > 2.0f;
                }
            }
            std::printf("  %s: %zu seeds, awake share %.1f %%, held < 0.5 r %.1f %%, moved > 2 r %.1f %%, fell %.1f %%, "
                        "fell or moved > 2 r %.1f %%\n",
                        u ? "seeds the hold rule drops" : "seeds it keeps", n, 100.0 * aw / std::max(1.0, total_awake),
                        100.0 * held / std::max<size_t>(1, n), 100.0 * moved / std::max<size_t>(1, n),
                        100.0 * fell / std::max<size_t>(1, n), 100.0 * (moved + fell) / std::max<size_t>(1, n));
        }
    }
    if (slope_host && !seed_at.empty()) print_fall_origins(*slope_host, seed_at, fallen_from);
    // FNV-1a over the positions' bits: two builds settle identically when these agree.
    uint64_t h = 1469598103934665603ull;
    for (const glm::vec3& x : solver->positions())
        for (float f : {x.x, x.y, x.z}) {
            uint32_t b;
            std::memcpy(&b, &f, 4);
            h = (h ^ b) * 1099511628211ull;
        }
    std::printf("  positions hash %016llx\n", (unsigned long long)h);
    if (!g_heights.empty() && !keep_heights_written) {
        keep_heights_written = true;
        std::map<std::pair<int, int>, float> top;
        for (size_t i = 0; i < solver->size(); ++i) {
            const glm::vec3 p = solver->positions()[i];
            const auto key = std::make_pair(int(std::floor(p.x / 0.008f)), int(std::floor(p.z / 0.008f)));
            auto it = top.find(key);
            const float y = p.y + solver->radii()[i];
            if (it == top.end()) top.emplace(key, y); else it->second = std::max(it->second, y);
        }
        std::ofstream f(g_heights);
        for (auto& [k, y] : top) f << k.first << ' ' << k.second << ' ' << y << '\n';
    }
    if (keep) *keep = solver; else delete solver;
    return out;
}

// Grains per second per substep: a settled-density block of n grains on the
// ground (the seeding lattice in a box), a few substeps timed.
static void throughput(size_t target, int substeps) {
    const float r = 0.005f;
    const float side = std::cbrt(float(target)) * kSeedSpacing * r;
    BoxSdf block({0, side / 2 + r, 0}, glm::vec3(side / 2 + r));
    auto seeds = seed_grains(block, glm::vec3(-side), glm::vec3(side * 1.5f), r, 1);
    SolverSettings s;
    s.damping = 1.0f;
    s.sleep_velocity = 0;  // every grain awake: the full cost per grain
    bench_solver(s);
    GrainSolver solver(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    solver.reserve(seeds.size());
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    solver.relax_overlaps(64, 8);
    solver.substep(1.0f / 480);  // warm-up (allocations)
    auto t0 = Clock::now();
    for (int k = 0; k < substeps; ++k) solver.substep(1.0f / 480);
    double sec = seconds_since(t0) / substeps;
    std::printf("throughput (all awake): %zu grains, %d %s iterations: %.3f s per substep = %.3g grains/s per substep\n",
                solver.size(), s.iterations, s.gauss_seidel ? "Gauss-Seidel" : "Jacobi", sec,
                double(solver.size()) / sec);
    // The same block with sleeping on: once (nearly) all of it rests, what a
    // substep costs (100k grains only: settling 1M takes too long here).
    if (target > 200'000) return;
    s.sleep_velocity = 0.005f;
    GrainSolver resting(s, std::make_shared<PlaneSdf>(glm::vec3(0, 1, 0), 0.0f));
    for (auto& p : solver.positions()) resting.add_grain(p, r);
    SubstepStats st;
    int k = 0;
    for (; k < 400 && st.sleeping < resting.size(); ++k) st = resting.substep(1.0f / 480);
    t0 = Clock::now();
    for (int j = 0; j < 10; ++j) st = resting.substep(1.0f / 480);
    std::printf("throughput (resting, %d substeps later): %zu grains, %zu asleep, %zu active: %.4f s per substep\n", k,
                resting.size(), st.sleeping, st.active, seconds_since(t0) / 10);
    std::fflush(stdout);
}

int run(Run& opt) {
    namespace cover = snowfx::plugin::cover;
    namespace mold = snowfx::plugin::mold;
    const double target = opt.number("target_grains");
    const double max_wall = opt.number("max_wall");
    const std::string out_dir = opt.text("png_dir");
    const bool stability = opt.yes("stability");
    if (opt.text("solver") != "gauss_seidel" && opt.text("solver") != "jacobi")
        throw Error("option solver: expected gauss_seidel or jacobi");
    g_gauss_seidel = opt.text("solver") == "gauss_seidel";
    if (opt.given("iterations")) g_iterations = int(opt.integer("iterations"));
    g_motion = opt.yes("motion");
    g_profile = opt.yes("profile");
    g_credit = opt.yes("credit");
    g_hold = opt.yes("hold");
    if (opt.text("hold_face") != "kinetic" && opt.text("hold_face") != "pile")
        throw Error("option hold_face: expected kinetic or pile");
    g_hold_pile = opt.text("hold_face") == "pile";
    if (opt.text("start") != "loose" && opt.text("start") != "rest") throw Error("option start: expected loose or rest");
    g_rest = opt.text("start") == "rest";
    g_packing = float(opt.number("packing"));
    if (!(g_packing > 0.2f && g_packing < 0.74f)) throw Error("option packing: expected a fraction in (0.2, 0.74)");
    g_heights = opt.text("heights");
    g_buried_depth = float(opt.number("buried_depth"));
    g_buried_slope = float(opt.number("buried_slope")) * 3.14159265f / 180.0f;
    if (!(target >= 1) || !(max_wall > 0)) throw Error("target_grains: expected >= 1; max_wall: > 0");
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::printf("threads: 2\n");

    const bool trace = opt.yes("trace");  // print the fastest grain every frame
    if (opt.yes("throughput")) {
        throughput(100'000, 10);
        if (opt.yes("throughput_1m")) throughput(1'000'000, 3);
        std::printf("peak RSS after throughput runs: %.0f MB\n", peak_rss_mb());
    }
    if (!opt.yes("settle")) return 0;

    const std::string ply = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip_res2.ply";
    snowfx::plugin::InputMesh dragon;
    dragon.name = "dragon";
    dragon.flags = SNOWFX_MESH_TARGET;
    opt.input(ply, "run scripts/fetch-assets.sh");
    if (!read_scan(ply, dragon.positions, dragon.indices)) throw Error("cannot read " + ply);
    // Scale to 1 m long, standing on y = 0; area-weighted vertex normals.
    auto& pos = dragon.positions;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& p : pos) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float scale = 1.0f / (hi.x - lo.x);
    for (auto& p : pos) p = (p - glm::vec3((lo.x + hi.x) / 2, lo.y, (lo.z + hi.z) / 2)) * scale;
    dragon.normals.assign(pos.size(), glm::vec3(0.0f));
    for (size_t i = 0; i + 2 < dragon.indices.size(); i += 3) {
        uint32_t a = dragon.indices[i], b = dragon.indices[i + 1], c = dragon.indices[i + 2];
        glm::vec3 n = glm::cross(pos[b] - pos[a], pos[c] - pos[a]);
        dragon.normals[a] += n, dragon.normals[b] += n, dragon.normals[c] += n;
    }
    for (auto& n : dragon.normals) n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 1, 0);
    std::vector<snowfx::plugin::InputMesh> meshes{dragon};

    auto t0 = Clock::now();
    cover::CoverSettings cs;
    cs.depth = 0.03;
    cs.rays = 16;
    cs.stability = stability;
    // As the generator does for source "mold": the cover's full deposit
    // ends at the face angle the grains hold (seed_hold.h cover_repose_deg;
    // cover_angle=pile: the preset's angle, main before).
    if (opt.text("cover_angle") != "hold" && opt.text("cover_angle") != "pile")
        throw Error("option cover_angle: expected hold or pile");
    const ReposePreset& preset = repose_preset(kDefaultRepose);
    const float pile = glm::radians(preset.angle_deg);
    const HoldAngles angles = g_hold_pile ? HoldAngles{pile, pile} : hold_angles(pile, preset.kinetic_friction);
    cs.repose_deg = opt.text("cover_angle") == "pile" ? double(preset.angle_deg) : cover_repose_deg(angles);
    if (opt.given("cover_repose")) cs.repose_deg = opt.number("cover_repose");
    cover::Coverage cov = cover::compute_coverage(meshes, cs, nullptr);
    mold::MoldSettings ms;
    ms.voxel_size = 0.004;
    mold::MoldResult mr = mold::build_mold(cov, meshes, ms, cs.depth, nullptr);
    std::printf("dragon: %zu triangles; cover (stability %s, repose %.1f deg) + mold (voxel 4 mm) in %.1f s: snow "
                "volume %.5f m3\n",
                dragon.indices.size() / 3, stability ? "on" : "off", cs.repose_deg, seconds_since(t0), mr.volume_m3);
    // The radius whose grains made (the seeds the hold rule keeps) number
    // the target (grain_count.h; radius=volume: every seed counted, main
    // before).
    glm::vec3 slo, shi;
    mr.snow->bounds(slo, shi);
    auto region_sdf = mold_region(*mr.snow);
    const HostSdf& region = *region_sdf;
    float radius = radius_for_seeds(mr.volume_m3, target);
    if (opt.text("radius") == "made" && g_rest && g_hold) {
        t0 = Clock::now();
        // The hold rule's host: the dragon's level set at a voxel of twice
        // the volume's radius (1/8 of the settle host's cost: 19 s at 1M).
        const LevelSetSdf count_host(dragon.positions, dragon.indices, 2 * radius, 6.0f);
        const GrainCount n =
            radius_for_grains(region, &count_host, slo, shi, mr.volume_m3, target, 1, &angles, g_packing);
        std::printf("radius for %.0f grains made: %.3f mm (the volume's: %.3f mm), %zu of %zu seeds held, %d "
                    "seeding%s, %.1f s\n",
                    target, n.radius * 1e3, radius * 1e3, n.made, n.seeded, n.passes, n.passes == 1 ? "" : "s",
                    seconds_since(t0));
        radius = n.radius;
    } else if (opt.text("radius") != "volume" && opt.text("radius") != "made") {
        throw Error("option radius: expected made or volume");
    }
    t0 = Clock::now();
    // The host as the solver's own level set (lock-free reads).
    auto host = std::make_shared<LevelSetSdf>(dragon.positions, dragon.indices, radius, 6.0f);
    std::printf("host level set (voxel %.2f mm) in %.1f s\n", radius * 1e3, seconds_since(t0));

    std::printf("dragon settle at radius %.3f mm (target %.0f grains):\n", radius * 1e3, target);
    GrainSolver* solver = nullptr;
    const std::string checkpoint_file = opt.text("checkpoint");
    const char* checkpoint = checkpoint_file.empty() ? nullptr : checkpoint_file.c_str();
    // A coarse level set of the dragon whose band reaches every seed (the
    // snow is 3 cm deep): the host's slope under each seed, for the fall-off
    // figures only.
    const LevelSetSdf slope_host(dragon.positions, dragon.indices, 0.004f, 16.0f);
    Settle big = settle(region, slo, shi, host, radius, max_wall, &solver, trace, checkpoint_file, &slope_host);
    const double per_sim_s = big.wall / big.simulated;
    std::printf("dragon settle: %zu grains (%zu fell off), simulated %.3f s, %zu substeps, wall %.1f s (%.3g grains/s "
                "per substep), sleeping %.1f %%: %s\n",
                big.grains, big.lost, big.simulated, big.substeps, big.wall,
                double(big.grains) * double(big.substeps) / big.wall, 100 * big.sleeping,
                big.settled > 0 ? "settled" : "not settled within the wall-time cap");
    std::printf("dragon settle: CPU %.1f s over %zu segment%s (%.2f cores on average)\n", big.cpu, big.segments,
                big.segments == 1 ? "" : "s", big.cpu / std::max(big.wall, 1e-9));
    std::printf("peak RSS: %.0f MB\n", peak_rss_mb());
    opt.figure("dragon settle: grains", double(big.grains), "");
    opt.figure("dragon settle: wall (target <= 600)", big.wall, "s");
    opt.figure("dragon settle: fell off", 100.0 * double(big.lost) / double(std::max<size_t>(big.grains, 1)), "% of the grains");
    opt.figure("peak RSS", peak_rss_mb(), "MB");
    grains_test::splat_grains(out_dir + "/dragon_grains_side.png", solver->positions(), solver->radii(), 2, 1024);
    grains_test::splat_grains(out_dir + "/dragon_grains_top.png", solver->positions(), solver->radii(), 1, 1024);
    std::printf("wrote %s/dragon_grains_{side,top}.png\n", out_dir.c_str());
    delete solver;
    if (big.settled < 0 && checkpoint) {
        std::printf("not settled: the state is in %s; the same command resumes it\n", checkpoint);
    } else if (big.settled < 0) {
        std::printf("extrapolation: settling the same mold with grains of twice the radius:\n");
        Settle small = settle(region, slo, shi, host, 2 * radius, 4 * max_wall);
        if (small.settled > 0)
            std::printf("dragon settle (extrapolated): %.2f s simulated (from %zu grains of %.3f mm) x %.1f s wall per "
                        "simulated s at %zu grains = %.0f s wall\n",
                        small.settled, small.grains, 2e3 * radius, per_sim_s, big.grains, small.settled * per_sim_s);
        else
            std::printf("dragon settle: the %zu-grain run did not settle either (%.2f s simulated)\n", small.grains,
                        small.simulated);
    }
    return 0;
}
