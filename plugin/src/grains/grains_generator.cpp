// Generator "grains": snow as grains settled on the host under PBD
// (grains/pbd_solver.h), output as one fused snow body (default) or as the
// grain points.
//
// Inputs, by "source":
//   source = "mold"   TARGET meshes are the objects to cover: the cover and
//                     mold pipelines (every "cover" and "mold" parameter, see
//                     cover/settings.cpp and mold/mold_generator.cpp) build
//                     the snow volume, whose level set is filled with grains;
//                     the grains collide with the TARGET and OCCLUDER meshes
//                     (an OpenVDB level set of their union: closed meshes).
//   source = "mesh"   TARGET meshes are closed snow meshes (e.g. a saved
//                     mold) whose inside is filled with grains; the grains
//                     collide with the OCCLUDER meshes (an OpenVDB level set
//                     of their union, closed meshes).
//   source = "pour"   no snow volume: grains are poured from a disc
//                     (pour_position, pour_radius; a point when 0) at
//                     pour_rate for pour_time (grains/grain_emitter.h) onto
//                     the TARGET and OCCLUDER meshes.
//   Occluders (meshes not covered) are clipped to the columns over the
//   snow's box (for a pour: the box a pile of the poured volume at the
//   preset's angle could cover) widened by max(a tenth of its width, 20
//   radii) (host_clip.h): a ground plane many times the object's size would
//   otherwise dominate the host level set (GBs at a fine voxel). Grains that
//   fall more than four radii below the host's lowest point, or beyond its
//   (clipped) sides, are removed (stat grains_lost): nothing brings them back.
//
// Parameters: the table in grains_params() below is their one description
// (name, type, default, range, unit, doc), with the cover's and the mold's
// (cover/settings.cpp, mold/mold_generator.cpp) for source = "mold"; `snowfx
// generators --markdown` prints it as docs/parameters/generators.md#grains,
// and docs/grains.md explains the model (the seeding's grain count, the repose
// presets' survey, sleeping, the pour).
// Outputs: mesh "grains:fused" with per-vertex snow_depth (output fused or
// both), points "grains" (output points or both).
// Stats: snow_volume_m3 and snow_area_m2 (the mold's mesh, source = "mold"),
// grain_count, grains_seeded (or poured), grains_lost, pour_late (grains the
// pour could not place by its end), seed_overlap (worst overlap left by the
// relaxation, fraction of the contact distance), seeds_asleep (seeds started
// asleep, grain_start.h), seeds_credited (started awake with a full sleep
// clock, grain_start.h), seeds_unheld and seeds_unheld_kg (seeds not made
// where the preset cannot hold them, and their mass as ice, seed_hold.h;
// 0 with repose custom or no host), sleeping_fraction, avalanche_moves (grains the
// avalanche projection moved, over every substep; 0 with it off),
// simulated_time_s, settled_time_s (end of the first frame with at least
// 99 % of the grains asleep, or -1), max_speed, grain_volume_m3.
#include "grains/grains_generator.h"

#include "abi/generator.h"
#include "grains/grain_emitter.h"
#include "grains/grain_fusion.h"
#include "grains/grain_seeding.h"
#include "grains/grain_start.h"
#include "grains/host_clip.h"
#include "grains/host_collision.h"
#include "grains/mold_region.h"
#include "grains/repose.h"
#include "grains/seed_hold.h"
#include "grains/sphere_volume.h"
#include "mold/mold.h"
#include "snowfx/common/constants.h"
#include "snowfx/common/snow_types.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace snowfx::plugin::grains {

// The generator's defaults besides friction (which the default preset sets).
SolverSettings default_settings() {
    SolverSettings s;
    s.iterations = 8;
    s.damping = 1.0f;
    s.sleep_velocity = 0.005f;
    s.sleep_time = 0.25f;
    s.stacking = 0.3f;
    s.rotation = false;
    apply(repose_preset(kDefaultRepose), s);
    return s;
}

namespace {

using namespace snowfx::plugin;

// The shake after seeding (GrainSolver::relax_overlaps): at most this many
// passes of so many iterations, until the worst overlap is below 1 %.
constexpr int kRelaxPasses = 64, kRelaxIterations = 8;
// "Settled": at least this fraction of the grains asleep.
constexpr double kSettledFraction = 0.99;
// Bulk packing of a settled pile (the pour's extent estimate only).
constexpr double kPilePacking = 0.6;
constexpr double kIceDensity = 917;  // kg/m³: a grain is a sphere of ice (the unheld seeds' mass)

// Snow types the grains have a repose preset for (fluffy's 50 degrees is beyond
// what the solver's piles hold: grains/repose.h).
bool has_repose_preset(const common::SnowType& t) {
    for (const ReposePreset& p : repose_presets())
        if (p.name == t.name) return true;
    return false;
}

std::vector<ParamDef> grains_params() {
    const SolverSettings d = default_settings();
    const auto F = SNOWFX_PARAM_FLOAT, I = SNOWFX_PARAM_INT, B = SNOWFX_PARAM_BOOL;
    std::string presets;
    for (auto& p : repose_presets()) presets += "|" + p.name;
    static const std::string repose_values = "custom" + presets;
    const std::string repose_doc = "A dry snow's repose preset (" + common::snow_type_angles(has_repose_preset) +
                                   " deg): friction and cohesion measured so that a poured pile stands at that "
                                   "angle; with source 'mold' the cover's repose angle is 5 deg above atan(kinetic friction), the "
                                   "steepest face the grains keep seeds on (its full deposit ends there), unless "
                                   "repose_angle is set. 'custom': the friction settings as given.";
    return {
        ParamRow::choice("source", "mesh", "mold|mesh|pour",
                   "Snow: 'mold' builds cover + mold on the TARGET meshes and fills it with grains; 'mesh': the "
                   "TARGET meshes are the closed snow volume to fill; 'pour': grains poured from pour_position."),
        ParamRow::choice("output", "fused", "fused|points|both",
                   "'fused': the settled grains as one snow mesh (grains closed by one radius); 'points': the grains "
                   "as sphere points; 'both'."),
        ParamRow::number("grain_radius", F, 0.005, 0, 1, "m", "Grain radius (> 0)."),
        ParamRow::choice("material", "snow", "snow|ice", "Material of the output."),
        ParamRow::choice("repose", kDefaultRepose, repose_values.c_str(), repose_doc),
        ParamRow::number("static_friction", F, d.static_friction, 0, 10, "", "Static friction (repose 'custom')."),
        ParamRow::number("kinetic_friction", F, d.kinetic_friction, 0, 10, "",
                     "Kinetic friction (<= static_friction; repose 'custom')."),
        ParamRow::number("rolling_resistance", F, d.rolling_resistance, 0, 10, "",
                     "Rolling resistance (repose 'custom'): friction of a contact a grain could roll over."),
        ParamRow::number("cohesion", F, d.cohesion, 0, 1, "", "Wet-snow cohesion, 0..1 (repose 'custom')."),
        ParamRow::number("avalanche", B, 0, 0, 1, "",
                     "The avalanche projection (grains/surface_avalanche.h) at the repose preset's angle: the "
                     "pile's surface is projected to no steeper than it while the grains settle. Off by default: "
                     "piles do not yet end at the angle from every initial shape (docs/grains-projection.md); no effect with repose 'custom'."),
        ParamRow::number("frames", I, 48, 0, 1e6, "", "Frames simulated before output."),
        ParamRow::number("substeps", I, 20, 1, 10000, "", "PBD substeps per frame (>= 1)."),
        ParamRow::number("iterations", I, d.iterations, 1, 1000, "", "Constraint iterations per substep."),
        ParamRow::number("damping", F, d.damping, 0, 1000, "1/s", "Velocity decay rate."),
        ParamRow::number("sleep_threshold", F, d.sleep_velocity, 0, 100, "m/s",
                     "Grains in contact slower than this for sleep_time fall asleep."),
        ParamRow::number("sleep_time", F, d.sleep_time, 0, 100, "s",
                     "How long a grain stays slow before it falls asleep."),
        ParamRow::number("stacking", F, d.stacking, 0, 100, "", "Shock-propagation strength (0 = off)."),
        ParamRow::number("rotation", B, d.rotation, 0, 1, "",
                     "Grains rotate like spheres (friction at the contact points, rolling resisted by "
                     "rolling_resistance); off: grains cannot roll (angular snow grains)."),
        ParamRow::vec3("pour_position", {0, 0.5, 0}, "m", "Centre of the pour's disc (source 'pour')."),
        ParamRow::number("pour_radius", F, 0.02, 0, 100, "m", "Radius of the pour's disc; 0: a point."),
        ParamRow::number("pour_rate", F, 1e-4, 0, 1e3, "m^3/s", "Grain volume poured per second."),
        ParamRow::number("pour_time", F, 1.0, 0, 1e6, "s", "How long the pour runs (from t = 0)."),
        ParamRow::number("pour_speed", F, 0.5, 0, 100, "m/s", "Downward speed of a poured grain."),
        ParamRow::number("host_voxel_size", F, 0.0, 0, 10, "m", "Level-set voxel; 0 = radius / 2."),
        ParamRow::number("max_grains", I, 5e6, 1, 2e9, "", "Upper limit on the grain count."),
    };
}

std::vector<ParamDef> all_params() {
    std::vector<ParamDef> t = grains_params();
    for (auto& d : cover::cover_params()) t.push_back(d);
    for (auto& d : mold::mold_params()) t.push_back(d);
    return t;
}

double mesh_area(const OutMesh& m) {
    double a = 0;
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
        glm::dvec3 p0 = m.positions[m.indices[i]], p1 = m.positions[m.indices[i + 1]], p2 = m.positions[m.indices[i + 2]];
        a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
    }
    return a;
}

std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// Union of the meshes with `flag`, as one triangle soup.
void gather(const std::vector<InputMesh>& meshes, uint32_t flag, std::vector<glm::vec3>& pos,
            std::vector<uint32_t>& idx) {
    for (auto& m : meshes) {
        if (!(m.flags & flag)) continue;
        uint32_t base = uint32_t(pos.size());
        pos.insert(pos.end(), m.positions.begin(), m.positions.end());
        for (uint32_t i : m.indices) idx.push_back(base + i);
    }
}

// The host meshes: `whole` (the covered objects) as they are, the other
// meshes with `flag` clipped to the columns over the snow's box widened by a
// margin (host_clip.h: a scene's ground plane is far larger than the part
// grains can reach). The margin, a tenth of the box's width or 20 radii,
// leaves room for grains sliding off the object to land beside it.
void gather_host(const std::vector<InputMesh>& meshes, uint32_t whole, uint32_t flag, const glm::vec3& lo,
                 const glm::vec3& hi, float radius, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    const float margin = std::max(0.1f * std::max(hi.x - lo.x, hi.z - lo.z), 20 * radius);
    const glm::vec2 clo(lo.x - margin, lo.z - margin), chi(hi.x + margin, hi.z + margin);
    for (auto& m : meshes) {
        if (m.flags & whole) {
            uint32_t base = uint32_t(pos.size());
            pos.insert(pos.end(), m.positions.begin(), m.positions.end());
            for (uint32_t i : m.indices) idx.push_back(base + i);
        } else if (m.flags & flag) {
            clip_to_columns(m.positions, m.indices, clo, chi, pos, idx);
        }
    }
}

SolverSettings solver_settings(const Params& p) {
    SolverSettings s = default_settings();
    if (p.get_string("repose") == "custom") {
        s.static_friction = float(p.get_float("static_friction"));
        s.kinetic_friction = float(p.get_float("kinetic_friction"));
        s.rolling_resistance = float(p.get_float("rolling_resistance"));
        s.cohesion = float(p.get_float("cohesion"));
    } else {
        apply(repose_preset(p.get_string("repose")), s);
        if (p.get_bool("avalanche")) {
            // The projection as surveyed (docs/grains-projection.md): slopes over three columns.
            s.avalanche_angle = glm::radians(repose_preset(p.get_string("repose")).angle_deg);
            s.avalanche_baseline = 3;
        }
    }
    s.iterations = int(p.get_int("iterations"));
    s.damping = float(p.get_float("damping"));
    s.sleep_velocity = float(p.get_float("sleep_threshold"));
    s.sleep_time = float(p.get_float("sleep_time"));
    s.stacking = float(p.get_float("stacking"));
    s.rotation = p.get_bool("rotation");
    validate(s);
    return s;
}

// The run's settings read from the parameters (the solver's apart).
struct RunSettings {
    float radius = 0;
    SolverSettings solver;
    int frames = 0, substeps = 0;
    float voxel = 0;         // m, the level sets' voxel
    float band_voxels = 0;   // their narrow band's half-width, voxels
    std::string source, output;
    float repose_deg = 0;    // the preset's angle (0 for custom)
    double max_grains = 0;
};

RunSettings run_settings(const Params& p) {
    RunSettings rs;
    rs.radius = float(p.get_float("grain_radius"));
    if (!(rs.radius > 0))
        throw InvalidArgument("grain_radius: expected a number > 0 (m), got " + str(rs.radius));
    rs.solver = solver_settings(p);
    rs.frames = int(p.get_int("frames"));
    rs.substeps = int(p.get_int("substeps"));
    if (rs.substeps < 1) throw InvalidArgument("substeps: expected an integer >= 1, got " + str(rs.substeps));
    rs.voxel = p.get_float("host_voxel_size") > 0 ? float(p.get_float("host_voxel_size")) : 0.5f * rs.radius;
    rs.source = p.get_string("source");
    rs.output = p.get_string("output");
    rs.repose_deg = p.get_string("repose") == "custom" ? 0.0f : repose_preset(p.get_string("repose")).angle_deg;
    rs.max_grains = double(p.get_int("max_grains"));
    // Bands wide enough for a grain plus a substep's motion (one radius).
    rs.band_voxels = std::max(3.0f, std::ceil(2.5f * rs.radius / rs.voxel) + 1);
    return rs;
}

// Refuses, before any level set is built, a run needing more grains than
// max_grains or more memory than the host allows.
void check_grain_count(const Context& ctx, const RunSettings& rs, double estimate) {
    if (estimate > rs.max_grains)
        throw InvalidArgument("grain_radius: " + str(rs.radius) + " m would need about " +
                              str(std::round(estimate)) + " grains, more than max_grains = " + str(rs.max_grains));
    // The solver's per-grain arrays and contacts, the output point and its copy: ~600 B a grain.
    require_memory(&ctx, "grain_radius", 600.0 * std::min(estimate, rs.max_grains),
                   str(std::round(estimate)) + " grains");
    if (rs.voxel < 1e-5f)
        throw InvalidArgument("host_voxel_size: expected >= 1e-5 m (or 0 with grain_radius >= 2e-5 m), got " +
                              str(rs.voxel));
}

// What the grains start from and land on: the host, and either the region
// to seed (with its box) or the pour.
struct Start {
    std::shared_ptr<const HostSdf> host;
    glm::vec3 host_lo{0.0f}, host_hi{0.0f};
    std::shared_ptr<const HostSdf> region;  // the snow volume to seed (mold, mesh)
    glm::vec3 lo{0.0f}, hi{0.0f};           // its box, or the pour's reach
    std::unique_ptr<GrainEmitter> pour;
    std::vector<glm::vec4> seeds;  // empty for a pour
};

// The host level set of the gathered meshes (lock-free reads), or none.
void make_host(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& idx, float voxel, float band,
               Start& st) {
    if (idx.empty()) return;
    auto ls = std::make_shared<LevelSetSdf>(pos, idx, voxel, band);
    ls->bounds(st.host_lo, st.host_hi);
    st.host = ls;
}

// source "mold": the cover and the mold on the TARGET meshes give the snow
// volume; the host is the TARGET and OCCLUDER meshes.
Start start_from_mold(const Context& ctx, const Params& p, const RunSettings& rs, Output& out) {
    cover::CoverSettings cs = cover::cover_settings(p, ctx.seed());
    // The cover's full deposit ends at the grains' face angle (seed_hold.h): the mold is not laid where the
    // grains cannot stay.
    if (rs.repose_deg > 0 && !(p.get_float("repose_angle") > 0))
        cs.repose_deg = cover_repose_deg(hold_angles(glm::radians(rs.repose_deg), rs.solver.kinetic_friction));
    mold::MoldSettings ms = mold::mold_settings(p, ctx.seed());
    if (!std::any_of(ctx.meshes().begin(), ctx.meshes().end(),
                     [](const InputMesh& m) { return (m.flags & SNOWFX_MESH_TARGET) != 0; }))
        throw InvalidArgument("meshes: source 'mold' expects at least one TARGET mesh (the object to cover)");
    ctx.progress("grains: cover and mold", 0.0);
    cover::Coverage cov = cover::compute_coverage(ctx.meshes(), cs, &ctx);
    mold::MoldResult mr = mold::build_mold(cov, ctx.meshes(), ms, cs.depth, &ctx);
    if (!mr.snow || mr.mesh.indices.empty())
        throw InvalidArgument("meshes: the cover left no snow on the TARGET meshes (nothing to fill with grains)");
    out.stats.push_back({"snow_volume_m3", mr.volume_m3, "m^3"});
    out.stats.push_back({"snow_area_m2", mesh_area(mr.mesh), "m^2"});
    check_grain_count(ctx, rs, mr.volume_m3 / std::pow(double(kSeedSpacing) * rs.radius, 3));
    Start st;
    mr.snow->bounds(st.lo, st.hi);
    st.region = mold_region(*mr.snow);
    // The host as our own level set (lock-free reads): mold::Sdf's
    // reads register an OpenVDB accessor per call, which serialises the
    // solver's threads. Needs closed TARGET / OCCLUDER meshes.
    std::vector<glm::vec3> host_pos;
    std::vector<uint32_t> host_idx;
    gather_host(ctx.meshes(), SNOWFX_MESH_TARGET, SNOWFX_MESH_OCCLUDER, st.lo, st.hi, rs.radius, host_pos, host_idx);
    make_host(host_pos, host_idx, rs.voxel, rs.band_voxels, st);
    return st;
}

// source "mesh": the TARGET meshes are the closed snow volume; the host is
// the OCCLUDER meshes.
Start start_from_mesh(const Context& ctx, const RunSettings& rs) {
    std::vector<glm::vec3> snow_pos;
    std::vector<uint32_t> snow_idx;
    gather(ctx.meshes(), SNOWFX_MESH_TARGET, snow_pos, snow_idx);
    if (snow_idx.empty())
        throw InvalidArgument("meshes: expected at least one TARGET mesh (the closed snow volume to fill)");
    // The lattice holds one grain per (2.2 r)³ of the snow volume (the
    // mesh's signed volume).
    double volume_m3 = 0;
    for (size_t i = 0; i + 2 < snow_idx.size(); i += 3)
        volume_m3 += glm::dot(glm::dvec3(snow_pos[snow_idx[i]]), glm::cross(glm::dvec3(snow_pos[snow_idx[i + 1]]),
                                                                            glm::dvec3(snow_pos[snow_idx[i + 2]]))) /
                     6;
    check_grain_count(ctx, rs, std::abs(volume_m3) / std::pow(double(kSeedSpacing) * rs.radius, 3));
    ctx.progress("grains: level sets", 0.0);
    Start st;
    auto snow = std::make_shared<LevelSetSdf>(snow_pos, snow_idx, rs.voxel, rs.band_voxels);
    snow->bounds(st.lo, st.hi);
    st.region = snow;
    std::vector<glm::vec3> host_pos;
    std::vector<uint32_t> host_idx;
    gather_host(ctx.meshes(), 0, SNOWFX_MESH_OCCLUDER, st.lo, st.hi, rs.radius, host_pos, host_idx);
    make_host(host_pos, host_idx, rs.voxel, rs.band_voxels, st);
    return st;
}

// source "pour": the emitter, and the host (TARGET and OCCLUDER meshes)
// clipped to the box a pile of the poured volume could cover.
Start start_from_pour(const Context& ctx, const Params& p, const RunSettings& rs) {
    EmitterSettings e;
    e.position = glm::vec3(p.get_vec3("pour_position"));
    e.radius = float(p.get_float("pour_radius"));
    e.rate = float(p.get_float("pour_rate"));
    e.duration = float(p.get_float("pour_time"));
    e.velocity = glm::vec3(0.0f, -float(p.get_float("pour_speed")), 0.0f);
    e.grain_radius = rs.radius;
    e.seed = ctx.seed();
    Start st;
    st.pour = std::make_unique<GrainEmitter>(e);
    check_grain_count(ctx, rs, double(st.pour->total()));
    // The box a cone of the poured bulk volume could cover, at the
    // preset's angle (30° for custom settings: wider), under the disc.
    const double bulk = double(e.rate) * e.duration / kPilePacking;
    const double tan_a = std::tan(glm::radians(rs.repose_deg > 0 ? double(rs.repose_deg) : 30.0));
    const float reach = e.radius + float(2 * std::cbrt(3 * bulk / (common::kPi * tan_a))) + 4 * rs.radius;
    st.lo = e.position - glm::vec3(reach, 0, reach);
    st.hi = e.position + glm::vec3(reach, 0, reach);
    std::vector<glm::vec3> host_pos;
    std::vector<uint32_t> host_idx;
    gather_host(ctx.meshes(), 0, SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER, st.lo, st.hi, rs.radius, host_pos,
                host_idx);
    if (host_idx.empty())
        throw InvalidArgument("meshes: source 'pour' expects a TARGET or OCCLUDER mesh under pour_position (the "
                              "ground the grains land on)");
    make_host(host_pos, host_idx, rs.voxel, rs.band_voxels, st);
    return st;
}

// Seeds the region (relaxing the seeds' overlaps), or makes room for the pour.
void seed_solver(const Context& ctx, const RunSettings& rs, Start& st, GrainSolver& solver, Output& out) {
    if (!st.region) {
        solver.reserve(st.pour->total());
        return;
    }
    st.seeds = seed_grains(*st.region, st.lo, st.hi, rs.radius, ctx.seed(), size_t(rs.max_grains));
    ctx.log(SNOWFX_LOG_INFO,
            "grains: seeded " + std::to_string(st.seeds.size()) + " grains of radius " + str(rs.radius));
    // At a settled layer's packing, only where the preset holds (seed_hold.h; a preset's angle and a host to
    // stand on needed), the buried grains asleep (grain_start.h).
    const float g_len = glm::length(rs.solver.gravity);
    const glm::vec3 up = g_len > 0 ? -rs.solver.gravity / g_len : kUp;
    std::vector<SeedColumn> columns = compact_seeds(*st.region, st.host.get(), st.seeds, kStartPacking, up);
    SeedHold hold;
    if (rs.repose_deg > 0 && st.host) {
        const HoldAngles angles = hold_angles(glm::radians(rs.repose_deg), rs.solver.kinetic_friction);
        hold = hold_seeds(columns, st.seeds, kStartPacking, angles, up);
        drop_unheld(hold, st.seeds, columns);
    }
    out.stats.push_back({"seeds_unheld", double(hold.dropped), "grains"});
    out.stats.push_back({"seeds_unheld_kg", kIceDensity * hold.dropped_m3, "kg"});
    solver.reserve(st.seeds.size());
    for (auto& g : st.seeds) solver.add_grain(glm::vec3(g), g.w);
    ctx.progress("grains: relaxing the seeds", 0.0);
    const float overlap = solver.relax_overlaps(kRelaxPasses, kRelaxIterations);
    out.stats.push_back({"seed_overlap", double(overlap), ""});
    const StartAtRest start = start_at_rest(solver, columns, kStartPacking, kBuriedDepth, kBuriedSlope, true, up);
    out.stats.push_back({"seeds_asleep", double(start.asleep), "grains"});
    out.stats.push_back({"seeds_credited", double(start.credited), "grains"});
}

// How the frames went.
struct SettleResult {
    size_t lost = 0;      // grains removed past the host's box
    double settled = -1;  // s: end of the first frame with kSettledFraction asleep (-1: never)
    size_t avalanched = 0;  // grain moves of the avalanche projection, every substep
    SubstepStats last;    // the last substep's
};

// The frames: substeps (the pour emitting before each), then the grains
// past the host's box (below it, or beside it by more than a few radii: in
// free fall with nothing left to land on) dropped.
SettleResult settle_frames(const Context& ctx, const RunSettings& rs, const Start& st, GrainSolver& solver) {
    const float inf = std::numeric_limits<float>::max(), radius = rs.radius;
    const glm::vec3 keep_lo = st.host ? st.host_lo - 4 * radius : glm::vec3(-inf);
    const glm::vec3 keep_hi =
        st.host ? glm::vec3(st.host_hi.x + 4 * radius, inf, st.host_hi.z + 4 * radius) : glm::vec3(inf);
    const double dt = 1.0 / (ctx.fps() * rs.substeps);
    SettleResult res;
    for (int f = 0; f < rs.frames; ++f) {
        for (int k = 0; k < rs.substeps; ++k) {
            ctx.check_cancel();
            if (st.pour) st.pour->emit(solver, (double(f) * rs.substeps + k + 1) * dt);
            res.last = solver.substep(float(dt));
            res.avalanched += res.last.avalanched;
        }
        res.lost += solver.remove_outside(keep_lo, keep_hi);
        const bool pouring = st.pour && st.pour->emitted() < st.pour->total();
        if (res.settled < 0 && !pouring && res.last.sleeping >= kSettledFraction * double(solver.size()))
            res.settled = (f + 1) / ctx.fps();
        ctx.progress("grains: settling", double(f + 1) / rs.frames);
    }
    return res;
}

// The settled grains as the outputs the parameter "output" asks for.
void write_grains(const Context& ctx, const Params& p, const RunSettings& rs, const Start& st,
                  const GrainSolver& solver, Output& out) {
    std::vector<glm::vec4> grains;
    grains.reserve(solver.size());
    for (size_t i = 0; i < solver.size(); ++i) grains.emplace_back(solver.positions()[i], solver.radii()[i]);
    if (rs.output != "points") {
        ctx.progress("grains: fusing", 0.0);
        FusedMesh fused = fuse_grains(grains, 0.5f * rs.radius, rs.radius, st.host.get());
        OutMesh m;
        m.name = "grains:fused";
        m.material = p.get_string("material");
        m.positions = std::move(fused.positions);
        m.normals = std::move(fused.normals);
        m.indices = std::move(fused.indices);
        m.attributes.push_back({"snow_depth", 1, std::move(fused.snow_depth)});
        out.meshes.push_back(std::move(m));
    }
    if (rs.output != "fused") {
        OutPoints pts;
        pts.name = "grains";
        pts.material = p.get_string("material");
        pts.xyzr = std::move(grains);
        out.points.push_back(std::move(pts));
    }
}

// The run's stats (the header's list).
void push_stats(const RunSettings& rs, const Context& ctx, const Start& st, const GrainSolver& solver,
                const SettleResult& res, Output& out) {
    const size_t count = solver.size();
    double volume = 0;
    for (float r : solver.radii()) volume += sphere_volume(double(r));
    out.stats.push_back({"grain_count", double(count), ""});
    if (st.pour) {
        out.stats.push_back({"grains_poured", double(st.pour->emitted()), ""});
        out.stats.push_back({"pour_late", double(st.pour->total() - st.pour->emitted()), ""});
    } else {
        out.stats.push_back({"grains_seeded", double(st.seeds.size()), ""});
    }
    out.stats.push_back({"grains_lost", double(res.lost), ""});
    out.stats.push_back(
        {"sleeping_fraction", count ? double(res.last.sleeping) / double(count) : 0.0, ""});
    out.stats.push_back({"avalanche_moves", double(res.avalanched), ""});
    out.stats.push_back({"simulated_time_s", rs.frames / ctx.fps(), "s"});
    out.stats.push_back({"settled_time_s", res.settled, "s"});
    out.stats.push_back({"max_speed", double(res.last.max_speed), "m/s"});
    out.stats.push_back({"grain_volume_m3", volume, "m^3"});
}

// 1. settings, 2. the snow volume (or pour) and the host, 3. seeding,
// 4. the frames, 5. output and stats.
void run_grains(const Context& ctx, const Params& p, Output& out) {
    const RunSettings rs = run_settings(p);
    Start st = rs.source == "mold"   ? start_from_mold(ctx, p, rs, out)
               : rs.source == "mesh" ? start_from_mesh(ctx, rs)
                                     : start_from_pour(ctx, p, rs);
    GrainSolver solver(rs.solver, st.host);
    seed_solver(ctx, rs, st, solver, out);
    const SettleResult res = settle_frames(ctx, rs, st, solver);
    write_grains(ctx, p, rs, st, solver, out);
    push_stats(rs, ctx, st, solver, res, out);
}

}  // namespace

Generator make_grains_generator() {
    Generator g;
    g.id = "grains";
    g.doc = "Snow as grains settled on the host with position-based dynamics (from a cover's mold, a closed snow mesh "
            "or a pour), output fused into one snow body or as sphere points.";
    g.params = all_params();
    g.run = run_grains;
    return g;
}

static const Registrar registrar(make_grains_generator());

}  // namespace snowfx::plugin::grains
