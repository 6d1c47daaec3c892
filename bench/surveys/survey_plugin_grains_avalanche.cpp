// Where a pile's degrees go under the avalanche projection
// (grains/surface_avalanche.h): a packed pile (tests/plugin_grains/
// pile_shapes.h) projected with the dynamics frozen, its flank measured
// (grain_scenes.h pile_angle, and pile_shapes.h flank_angle: the top
// surface grains' fit, which reads a carved cone at its angle; project=0
// measures the carved pile itself) right after the projection converges, then
// again after the solver has settled it at the preset's settings (with or
// without the projection running in the solver, and with the projected
// grains starting asleep or awake); or a pile poured at those settings
// (pour, emit) and settled. Per pile and per shape: mean and SE over seeds
// of each stage.
#include "../tests/plugin_grains/pile_shapes.h"
#include "grains/grains_generator.h"
#include "grains/repose.h"
#include "grains/surface_avalanche.h"
#include "harness/harness.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

using namespace snowfx::plugin::grains;

SNOWFX_BENCHMARK("survey_plugin_grains_avalanche", Kind::survey,
                 "Flank angle of packed piles right after the avalanche projection (dynamics frozen) and after the "
                 "solver settles them: per pile, and mean and SE over seeds.",
                 {{"preset", "granular", "repose preset"},
                  {"shapes", "cone68 cone80 column20", "initial shapes (tests/plugin_grains/pile_shapes.h; pour and emit: poured, then settled)"},
                  {"seeds", "2", "piles per shape"},
                  {"seed0", "1", "first seed"},
                  {"n", "2000", "grains per pile"},
                  {"cell", "4", "the projection's column width, radii"},
                  {"baseline", "3", "columns over which the projection measures a slope"},
                  {"pocket", "0", "the projection's pocket reach, radii, frozen and in the solver (0: a moved grain stays where it first touches)"},
                  {"height", "surface", "the frozen projection's column height: surface (where a dropped grain rests; what the solver's projection uses) or mass (volume at packing 0.6)"},
                  {"settle_s", "3", "longest settle after the projection, simulated seconds (0: none)"},
                  {"asleep", "0", "0/1: the projected grains start asleep"},
                  {"in_solver", "1", "0/1: the projection also runs in the solver while it settles"},
                  {"project", "1", "0/1: project the packed pile (0: measure the carved pile as it is; the reference)"},
                  {"profile", "0", "1: print the projected pile's radial profile (highest grain top per 2 r bin, all azimuths)"},
                  {"deposit", "0", "1: print the moved grains' deposit (contacts, local packing) against the unmoved grains', and which grains the settle moves"},
                  {"passes", "512", "the most passes of one projection in the solver"},
                  {"every", "24", "substeps between projections in the solver"},
                  {"relax", "0", "rounds of the deposit's relaxation after the frozen projection: the moved grains alone settle (the rest asleep, no projection) for relax_s, then the projection runs again (0: none)"},
                  {"relax_passes", "0", "> 0: the frozen projection stops after this many passes before each relaxation round, so the deposit is relaxed as it is built (0: to convergence)"},
                  {"relax_s", "0.1", "simulated seconds of each relaxation round"},
                  {"threads", "1", "oneTBB threads"}});

namespace {

struct Stats {
    std::vector<double> v;
    void add(double x) { v.push_back(x); }
    double mean() const {
        double m = 0;
        for (double x : v) m += x;
        return v.empty() ? 0 : m / double(v.size());
    }
    double se() const {
        if (v.size() < 2) return 0;
        const double m = mean();
        double s = 0;
        for (double x : v) s += (x - m) * (x - m);
        return std::sqrt(s / double(v.size() - 1) / double(v.size()));
    }
};

// The deposit the projection leaves: for the moved grains and for the
// unmoved ones, split into column tops (the highest grain of each 2 r
// square column: the surface) and buried grains, the mean count of grains
// touching (centres within 2.1 r) and the local packing fraction (grain
// volume whose centres lie within 4 r, over that sphere's volume, the
// grain itself included; a buried grain of a bulk at packing φ reads about
// φ, a surface grain about half of it).
void print_deposit(const std::vector<glm::vec3>& x, float r, const std::vector<uint8_t>& moved) {
    const float cell = 2 * r;
    std::vector<uint8_t> is_top(x.size(), 0);
    {
        std::unordered_map<int64_t, size_t> top;
        for (size_t i = 0; i < x.size(); ++i) {
            const int64_t k = (int64_t(std::floor(x[i].x / cell)) << 32) ^ int64_t(uint32_t(int(std::floor(x[i].z / cell))));
            auto [it, fresh] = top.emplace(k, i);
            if (!fresh && x[i].y > x[it->second].y) it->second = i;
        }
        for (auto& kv : top) is_top[kv.second] = 1;
    }
    double contacts[2][2] = {}, packing[2][2] = {};
    size_t count[2][2] = {};
    const float touch = 2.1f * r, shell = 4 * r;
    for (size_t i = 0; i < x.size(); ++i) {
        int c = 0, in = 0;
        for (size_t j = 0; j < x.size(); ++j) {
            const float d = glm::length(x[j] - x[i]);
            if (j != i && d < touch) ++c;
            if (d < shell) ++in;
        }
        const int m = moved[i] ? 1 : 0, t = is_top[i];
        contacts[m][t] += c, packing[m][t] += double(in) * r * r * r / (double(shell) * shell * shell), ++count[m][t];
    }
    for (int m = 0; m < 2; ++m)
        for (int t = 0; t < 2; ++t)
            if (count[m][t] > 0)
                std::printf("    deposit: %s %s grains: %zu, contacts %.2f, packing %.3f\n", m ? "moved" : "unmoved",
                            t ? "top" : "buried", count[m][t], contacts[m][t] / double(count[m][t]),
                            packing[m][t] / double(count[m][t]));
}

// The generator's settings at the preset, the projection in the solver
// (at the preset's angle and the survey's cell and baseline) or not.
SolverSettings pile_settings(snowfx::bench::Run& b, const ReposePreset& preset) {
    SolverSettings s = default_settings();
    apply(preset, s);
    if (b.integer("in_solver") != 0) {
        s.avalanche_angle = glm::radians(float(preset.angle_deg));
        s.avalanche_cell = float(b.number("cell"));
        s.avalanche_baseline = int(b.integer("baseline"));
        s.avalanche_pocket = float(b.number("pocket"));
        s.avalanche_passes = int(b.integer("passes"));
        s.avalanche_every = int(b.integer("every"));
    } else {
        s.avalanche_angle = 0;
    }
    return s;
}

}  // namespace

int run(snowfx::bench::Run& b) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(int(b.integer("threads"))));
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    const ReposePreset& preset = repose_preset(b.text("preset"));
    const int seeds = int(b.integer("seeds")), n = int(b.integer("n"));
    const uint64_t seed0 = uint64_t(b.integer("seed0"));
    const float r = 0.01f, dt = kDefaultDt, settle_s = float(b.number("settle_s"));
    const glm::vec3 up(0, 1, 0);
    const std::string height_name = b.text("height");
    if (height_name != "surface" && height_name != "mass")
        throw snowfx::bench::Error("option height: expected surface or mass; got \"" + height_name + "\"");
    const AvalancheSettings::Height height =
        height_name == "surface" ? AvalancheSettings::Height::surface : AvalancheSettings::Height::mass;
    const PlaneSdf ground(up, 0.0f);
    for (const std::string& name : b.words("shapes")) {
        grains_test::PileShape shape;
        if (!grains_test::parse_shape(name, shape) || shape.loose)
            throw snowfx::bench::Error("option shapes: \"" + name + "\" is not pour, emit, a packed cone or column");
        Stats start, projected, settled, peak_p, peak_s;
        Stats f_start, f_projected, f_settled;  // flank_angle (the top surface grains' fit)
        Stats f_map;                            // the same fit to the projection's own height map
        const bool poured = shape.kind == grains_test::PileShape::Pour || shape.kind == grains_test::PileShape::Emit;
        for (int k = 0; k < seeds && poured; ++k) {
            // A poured pile has no start to project: poured at the preset's
            // settings (the projection in the solver or not), then settled.
            const uint64_t seed = seed0 + uint64_t(k);
            GrainSolver solver(pile_settings(b, preset), std::make_shared<PlaneSdf>(up, 0.0f));
            const float pour_s = shape.kind == grains_test::PileShape::Emit ? float(n) / 300.0f : 0.0f;
            const grains_test::PileRun run = grains_test::run_pile(solver, shape, n, r, dt, pour_s + settle_s, seed,
                                                                   preset.angle_deg + 5.0);
            settled.add(run.angle_deg), peak_s.add(run.peak), f_settled.add(run.flank_deg);
            std::printf("  %s seed %d: %zu grains; settled %.1f deg (top grains %.1f deg, peak %.3f m) at %.2f s; "
                        "asleep beyond %.0f deg: %zu\n",
                        shape.name().c_str(), int(seed), run.grains, run.angle_deg, run.flank_deg, run.peak, run.settled_s,
                        preset.angle_deg + 5.0, run.steep_asleep_max);
        }
        for (int k = 0; k < seeds && !poured; ++k) {
            const uint64_t seed = seed0 + uint64_t(k);
            std::vector<glm::vec3> x = grains_test::packed_shape(shape, n, r, seed);
            const std::vector<float> rad(x.size(), r);
            const std::vector<glm::vec3> v(x.size(), glm::vec3(0.0f));
            AvalancheSettings a;
            a.tan_angle = std::tan(glm::radians(float(preset.angle_deg)));
            a.cell = float(b.number("cell")) * r;
            a.baseline = int(b.integer("baseline"));
            a.rest_speed = 1.0f;
            a.max_passes = 1 << 16;
            a.height = height;
            a.pocket_reach = float(b.number("pocket")) * r;
            const grains_test::PileAngle a0 = grains_test::pile_angle(x, r);
            const float steep0 = steepest_surface_slope(x, rad, v, &ground, up, a);
            const double fa0 = grains_test::flank_angle(x, r).mean_deg;
            const int relax_passes = int(b.integer("relax_passes"));
            if (relax_passes > 0) a.max_passes = relax_passes;
            AvalancheResult out =
                b.integer("project") != 0 ? avalanche_surface(x, rad, v, &ground, up, a) : AvalancheResult{};
            const float steep1 = steepest_surface_slope(x, rad, v, &ground, up, a);
            std::vector<uint8_t> ever(x.size(), 0);
            for (uint32_t i : out.moved_ids) ever[i] = 1;
            for (int round = 0; round < int(b.integer("relax")) && b.integer("project") != 0; ++round) {
                SolverSettings rs = pile_settings(b, preset);
                rs.avalanche_angle = 0;
                GrainSolver relax(rs, std::make_shared<PlaneSdf>(up, 0.0f));
                for (const glm::vec3& p : x) relax.add_grain(p, r);
                GrainState st = relax.state();
                for (size_t i = 0; i < x.size(); ++i) st.asleep[i] = ever[i] ? 0 : 1;
                st.anchor = st.x;
                relax.restore(std::move(st));
                const int steps = int(std::lround(b.number("relax_s") / dt));
                for (int k = 0; k < steps; ++k) relax.substep(dt);
                double shift = 0, sink = 0;
                size_t awake_unmoved = 0;
                for (size_t i = 0; i < x.size(); ++i) {
                    const glm::vec3 d = relax.positions()[i] - x[i];
                    shift = std::max(shift, double(glm::length(d)));
                    if (ever[i]) sink -= d.y;
                    else awake_unmoved += glm::length(d) > 0;
                }
                x = relax.positions();
                const AvalancheResult again = avalanche_surface(x, rad, v, &ground, up, a);
                for (uint32_t i : again.moved_ids) ever[i] = 1;
                std::printf("    relax round %d: largest shift %.4f m, moved grains sank %.4f m on average, unmoved "
                            "grains shifted %zu; projection again: %zu moves (%s); top grains %.2f deg\n",
                            round + 1, shift, sink / double(std::max<size_t>(1, out.moved_ids.size())), awake_unmoved,
                            again.moved, again.converged ? "converged" : "NOT converged",
                            grains_test::flank_angle(x, r).mean_deg);
                out.moved += again.moved, out.passes += again.passes, out.converged = again.converged;
                if (again.moved == 0) break;
            }
            a.max_passes = 1 << 16;
            const grains_test::PileAngle a1 = grains_test::pile_angle(x, r);
            const double fa1 = grains_test::flank_angle(x, r).mean_deg;
            // The projection's own surface: its columns' heights, fitted as
            // flank_angle fits the top grains (what the stop rule holds at
            // the angle, against what the grains show).
            std::vector<glm::dvec3> map_tops;
            for (const glm::vec3& c : surface_columns(x, rad, v, &ground, up, a)) map_tops.push_back(glm::dvec3(c));
            const double fmap = grains_test::flank_fit(map_tops).mean_deg;
            start.add(a0.mean_deg), projected.add(a1.mean_deg), peak_p.add(a1.peak);
            f_start.add(fa0), f_projected.add(fa1), f_map.add(fmap);
            if (b.integer("profile") != 0) {
                // Highest grain top and grain count per radial bin of 2 r,
                // over all azimuths: the shape pile_angle's sectors see.
                std::vector<double> top(64, 0.0);
                std::vector<int> count(64, 0);
                for (const glm::vec3& p : x) {
                    const size_t bin = std::min<size_t>(63, size_t(std::hypot(p.x, p.z) / (2 * r)));
                    top[bin] = std::max(top[bin], double(p.y + r)), ++count[bin];
                }
                std::printf("  profile (radius m: highest top m, grains):");
                for (size_t i = 0; i < 64; ++i)
                    if (count[i] > 0) std::printf(" %.2f: %.3f, %d;", (double(i) + 0.5) * 2 * r, top[i], count[i]);
                std::printf("\n");
            }
            std::printf("  %s seed %d: %zu grains; start %.1f deg (peak %.3f m, steepest column %.1f deg); projected "
                        "(%s, %d passes, %zu moves): %.1f deg (peak %.3f m, steepest column %.1f deg); top grains "
                        "%.1f -> %.1f deg (height map %.1f deg)",
                        shape.name().c_str(), int(seed), x.size(), a0.mean_deg, a0.peak,
                        glm::degrees(std::atan(steep0)), out.converged ? "converged" : "NOT converged", out.passes,
                        out.moved, a1.mean_deg, a1.peak, glm::degrees(std::atan(steep1)), fa0, fa1, fmap);
            const std::vector<uint8_t>& moved = ever;
            const bool deposit = b.integer("deposit") != 0;
            if (deposit) {
                std::printf("\n");
                print_deposit(x, r, moved);
            }
            if (settle_s > 0) {
                GrainSolver solver(pile_settings(b, preset), std::make_shared<PlaneSdf>(up, 0.0f));
                for (const glm::vec3& p : x) solver.add_grain(p, r);
                if (b.integer("asleep") != 0) {  // every grain asleep where the projection left it
                    GrainState st = solver.state();
                    std::fill(st.asleep.begin(), st.asleep.end(), uint8_t(1));
                    st.anchor = st.x;
                    solver.restore(std::move(st));
                }
                double t = 0;
                size_t avalanched = 0;
                while (t < settle_s) {
                    const SubstepStats st = solver.substep(dt);
                    t += dt;
                    avalanched += st.avalanched;
                    if (st.sleeping >= 0.99 * double(solver.size()) && t > 0.1) break;
                }
                if (deposit) {
                    // Which grains the settle moved (by more than a radius,
                    // and how far they went down), moved by the projection or not.
                    size_t shifted[2] = {}, total[2] = {};
                    double drop[2] = {};
                    for (size_t i = 0; i < x.size(); ++i) {
                        const glm::vec3 d = solver.positions()[i] - x[i];
                        ++total[moved[i]];
                        if (glm::length(d) > r) ++shifted[moved[i]], drop[moved[i]] -= d.y;
                    }
                    for (int m = 0; m < 2; ++m)
                        std::printf("    settle: %s grains shifted > r: %zu of %zu (mean drop %.4f m)\n",
                                    m ? "moved" : "unmoved", shifted[m], total[m],
                                    shifted[m] ? drop[m] / double(shifted[m]) : 0.0);
                    std::printf("    settle: %zu further projection moves in the solver\n", avalanched);
                    print_deposit(solver.positions(), r, moved);
                }
                const grains_test::PileAngle a2 = grains_test::pile_angle(solver.positions(), r);
                const double fa2 = grains_test::flank_angle(solver.positions(), r).mean_deg;
                settled.add(a2.mean_deg), peak_s.add(a2.peak), f_settled.add(fa2);
                std::printf("; settled %.1f deg (top grains %.1f deg, peak %.3f m) at %.2f s", a2.mean_deg, fa2, a2.peak, t);
            }
            std::printf("\n");
        }
        std::printf("%s %s, %d seeds, cell %.0f r, baseline %d: start %.2f +- %.2f, projected %.2f +- %.2f (peak "
                    "%.3f m), settled %.2f +- %.2f deg (peak %.3f m); target %.1f\n",
                    preset.name.c_str(), shape.name().c_str(), seeds, b.number("cell"), int(b.integer("baseline")),
                    start.mean(), start.se(), projected.mean(), projected.se(), peak_p.mean(), settled.mean(),
                    settled.se(), peak_s.mean(), preset.angle_deg);
        std::printf("%s %s top grains (flank_angle): start %.2f +- %.2f, projected %.2f +- %.2f, settled %.2f +- %.2f "
                    "deg; the projection's height map %.2f +- %.2f deg\n",
                    preset.name.c_str(), shape.name().c_str(), f_start.mean(), f_start.se(), f_projected.mean(),
                    f_projected.se(), f_settled.mean(), f_settled.se(), f_map.mean(), f_map.se());
        b.figure(shape.name() + ": flank after the projection", projected.mean(), "deg");
        b.figure(shape.name() + ": flank after the settle", settled.mean(), "deg");
        b.figure(shape.name() + ": top grains' flank after the settle", f_settled.mean(), "deg");
    }
    return 0;
}
