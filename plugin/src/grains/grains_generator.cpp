// Generator "grains": fills a snow volume with grains and lets them settle
// on the host under PBD (grains/pbd_solver.h).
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
//   Occluders (meshes not covered) are clipped to the columns over the
//   snow's box widened by max(a tenth of its width, 20 radii) (host_clip.h):
//   a ground plane many times the object's size would otherwise dominate the
//   host level set (GBs at a fine voxel). Grains that fall more than four
//   radii below the host's lowest point, or beyond its (clipped) sides, are
//   removed (stat grains_lost): nothing brings them back.
//
// Parameters (plus the cover's and the mold's for source = "mold"):
//   source            "mold" or "mesh" (above).
//   grain_radius      m, > 0. Grain count ≈ 0.39 V' / (4/3 π r³), V' the
//                     snow volume shrunk by one radius: one uniform random
//                     grain per cubic cell of side 2.2 r (packing fraction
//                     π/6 (2/2.2)³ ≈ 0.39, grain_seeding.h), the overlaps
//                     relaxed away before the simulation.
//   material          "snow" or "ice": the material the grain points carry.
//   static_friction   μs >= 0, grain-grain and grain-host; with kinetic_friction
//                     it sets how steep the settled snow stands.
//   kinetic_friction  μk >= 0, <= static_friction: friction while sliding.
//   rolling_resistance μr >= 0: friction of a grain-grain contact that a grain
//                     rests on alone (it could roll over it); with rotation,
//                     the limit on a contact's rolling torque, μr r N.
//   rotation          grains rotate (pbd_solver.h): piles stand near
//                     atan μ with μr = μ and stacking 0, but thin layers of
//                     these spheres roll off slopes a non-rotating layer
//                     holds. Off by default.
//   cohesion          0..1: pull between nearly touching grains (wet snow).
//   repose            "custom" (the four settings above as given) or a dry
//                     snow's repose preset, "coarse" (39°), "granular" (42°),
//                     "fine" (48.5°): replaces static_friction,
//                     kinetic_friction, rolling_resistance and cohesion with
//                     measured values whose poured pile stands at that angle
//                     (grains/repose.h). With source = "mold" the preset's
//                     angle is also the cover's angle of repose (its
//                     stability step) unless the cover's repose_angle is
//                     set: the cover then leaves only snow these grains can
//                     hold (its snow_type default, fluffy 50°, is steeper
//                     than any preset's pile, and grains seeded there slide).
//   frames            frames simulated (at the host's fps) before output.
//   substeps          PBD substeps per frame (>= 1); keep the fastest grain
//                     under one radius per substep.
//   iterations        constraint iterations per substep (>= 1; Gauss–Seidel,
//                     pbd_solver.h): 8 hold a layer 10 radii thick on a 30°
//                     slope (test_seeded_layer_on_slope.cpp), 4 do not.
//   damping           1/s, velocity decay.
//   sleep_threshold   m/s: grains in contact slower than this stay put.
//   stacking          shock-propagation strength (0 = off), keeps piles from
//                     creeping under the iterations' slow convergence.
//   host_voxel_size   m; 0 = half the grain radius. Voxel of the host's and
//                     the snow volume's level sets.
//   max_grains        refuse radii that would need more grains than this.
//   fuse_mesh         also output the settled grains re-fused into a mesh
//                     (level set of the grains, closed by one radius,
//                     voxel half a radius) with per-vertex snow_depth.
//   seed              the host's seed (jitter of the seeding lattice).
// Outputs: points "grains" (x, y, z, r); optionally mesh "grains:fused".
// Stats: snow_volume_m3 and snow_area_m2 (the mold's mesh, source = "mold"),
// grain_count, grains_seeded, grains_lost, seed_overlap (worst overlap left by
// the relaxation, fraction of the contact distance), sleeping_fraction,
// simulated_time_s, settled_time_s (end of the first frame with at least
// 99 % of the grains asleep, or -1), max_speed, grain_volume_m3.
#include "grains/grains_generator.h"

#include "grains/grain_fusion.h"
#include "grains/grain_seeding.h"
#include "grains/host_clip.h"
#include "grains/host_collision.h"
#include "grains/mold_region.h"
#include "grains/pbd_solver.h"
#include "grains/repose.h"
#include "mold/mold.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace snowfx::grains {
namespace {

using namespace snowfx::plugin;

// The shake after seeding (GrainSolver::relax_overlaps): at most this many
// passes of so many iterations, until the worst overlap is below 1 %.
constexpr int kRelaxPasses = 64, kRelaxIterations = 8;
// "Settled": at least this fraction of the grains asleep.
constexpr double kSettledFraction = 0.99;

ParamDef number(const std::string& name, snowfx_param_type type, double def, double lo, double hi,
                const std::string& unit, const std::string& doc) {
    ParamDef d;
    d.name = name, d.type = type, d.default_number[0] = def, d.min_value = lo, d.max_value = hi;
    d.unit = unit, d.doc = doc;
    return d;
}

ParamDef choice(const std::string& name, const std::string& def, const std::string& values, const std::string& doc) {
    ParamDef d;
    d.name = name, d.type = SNOWFX_PARAM_ENUM, d.default_string = def, d.enum_values = values, d.doc = doc;
    return d;
}

std::vector<ParamDef> grains_params() {
    return {
        choice("source", "mesh", "mold|mesh",
               "Snow volume: 'mold' builds cover + mold on the TARGET meshes; 'mesh': the TARGET meshes are the "
               "closed snow volume."),
        number("grain_radius", SNOWFX_PARAM_FLOAT, 0.005, 0, 1, "m", "Grain radius (> 0)."),
        choice("material", "snow", "snow|ice", "Material of the grain points."),
        number("static_friction", SNOWFX_PARAM_FLOAT, 0.7, 0, 10, "", "Static friction coefficient."),
        number("kinetic_friction", SNOWFX_PARAM_FLOAT, 0.6, 0, 10, "", "Kinetic friction (<= static_friction)."),
        number("rolling_resistance", SNOWFX_PARAM_FLOAT, 0.1, 0, 10, "",
               "Friction of a contact a grain could roll over (held by that contact alone)."),
        number("cohesion", SNOWFX_PARAM_FLOAT, 0.0, 0, 1, "", "Wet-snow cohesion, 0..1."),
        choice("repose", "custom", "custom|coarse|granular|fine",
               "'custom': the friction and cohesion settings as given; otherwise a dry snow's repose preset (coarse "
               "39, granular 42, fine 48.5 deg) replacing them; with source 'mold' it is also the cover's repose "
               "angle unless repose_angle is set."),
        number("frames", SNOWFX_PARAM_INT, 48, 0, 1e6, "", "Frames simulated before output."),
        number("substeps", SNOWFX_PARAM_INT, 20, 1, 10000, "", "PBD substeps per frame (>= 1)."),
        number("iterations", SNOWFX_PARAM_INT, 8, 1, 1000, "", "Constraint iterations per substep."),
        number("damping", SNOWFX_PARAM_FLOAT, 1.0, 0, 1000, "1/s", "Velocity decay rate."),
        number("sleep_threshold", SNOWFX_PARAM_FLOAT, 0.005, 0, 100, "m/s",
               "Grains in contact slower than this do not move."),
        number("stacking", SNOWFX_PARAM_FLOAT, 0.3, 0, 100, "", "Shock-propagation strength (0 = off)."),
        number("rotation", SNOWFX_PARAM_BOOL, 0, 0, 1, "",
               "Grains rotate like spheres: friction at the contact points, rolling resisted by "
               "rolling_resistance; with rolling_resistance = friction and stacking 0 piles stand at atan(friction). "
               "Off: grains cannot roll (angular snow grains), piles stand 11-20 deg steeper and layers hold on "
               "slopes."),
        number("host_voxel_size", SNOWFX_PARAM_FLOAT, 0.0, 0, 10, "m", "Level-set voxel; 0 = radius / 2."),
        number("max_grains", SNOWFX_PARAM_INT, 5e6, 1, 2e9, "", "Upper limit on the grain count."),
        number("fuse_mesh", SNOWFX_PARAM_BOOL, 0, 0, 1, "", "Also output the grains re-fused into a mesh."),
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

void run_grains(const Context& ctx, const Params& p, Output& out) {
    const float radius = float(p.get_float("grain_radius"));
    if (!(radius > 0)) throw InvalidArgument("grain_radius: expected a number > 0 (m), got " + str(radius));
    SolverSettings s;
    s.static_friction = float(p.get_float("static_friction"));
    s.kinetic_friction = float(p.get_float("kinetic_friction"));
    s.rolling_resistance = float(p.get_float("rolling_resistance"));
    s.cohesion = float(p.get_float("cohesion"));
    if (p.get_string("repose") != "custom") apply(repose_preset(p.get_string("repose")), s);
    s.iterations = int(p.get_int("iterations"));
    s.damping = float(p.get_float("damping"));
    s.sleep_velocity = float(p.get_float("sleep_threshold"));
    s.stacking = float(p.get_float("stacking"));
    s.rotation = p.get_bool("rotation");
    validate(s);
    const int frames = int(p.get_int("frames")), substeps = int(p.get_int("substeps"));
    if (substeps < 1) throw InvalidArgument("substeps: expected an integer >= 1, got " + str(substeps));
    const float voxel = p.get_float("host_voxel_size") > 0 ? float(p.get_float("host_voxel_size")) : 0.5f * radius;

    const double max_grains = double(p.get_int("max_grains"));
    // Refuse before any level set is built.
    auto too_many = [&](double estimate) {
        if (estimate > max_grains)
            throw InvalidArgument("grain_radius: " + str(radius) + " m would need about " + str(std::round(estimate)) +
                                  " grains, more than max_grains = " + str(max_grains));
        // The solver's per-grain arrays and contacts, the output point and its copy: ~600 B a grain.
        require_memory(&ctx, "grain_radius", 600.0 * std::min(estimate, max_grains),
                       str(std::round(estimate)) + " grains");
        if (voxel < 1e-5f)
            throw InvalidArgument("host_voxel_size: expected >= 1e-5 m (or 0 with grain_radius >= 2e-5 m), got " +
                                  str(voxel));
    };
    // Bands wide enough for a grain plus a substep's motion (one radius).
    const float band_voxels = std::max(3.0f, std::ceil(2.5f * radius / voxel) + 1);

    std::shared_ptr<const HostSdf> host, region;
    glm::vec3 host_lo(0.0f), host_hi(0.0f);
    glm::vec3 lo, hi;
    if (p.get_string("source") == "mold") {
        cover::CoverSettings cs = cover::cover_settings(p, ctx.seed());
        if (p.get_string("repose") != "custom" && !(p.get_float("repose_angle") > 0))
            cs.repose_deg = repose_preset(p.get_string("repose")).angle_deg;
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
        too_many(mr.volume_m3 / std::pow(double(kSeedSpacing) * radius, 3));
        mr.snow->bounds(lo, hi);
        region = mold_region(*mr.snow);
        // The host as our own level set (lock-free reads): mold::Sdf's
        // reads register an OpenVDB accessor per call, which serialises the
        // solver's threads. Needs closed TARGET / OCCLUDER meshes.
        std::vector<glm::vec3> host_pos;
        std::vector<uint32_t> host_idx;
        gather_host(ctx.meshes(), SNOWFX_MESH_TARGET, SNOWFX_MESH_OCCLUDER, lo, hi, radius, host_pos, host_idx);
        auto ls = std::make_shared<LevelSetSdf>(host_pos, host_idx, voxel, band_voxels);
        ls->bounds(host_lo, host_hi);
        host = ls;
    } else {
        std::vector<glm::vec3> snow_pos, host_pos;
        std::vector<uint32_t> snow_idx, host_idx;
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
        too_many(std::abs(volume_m3) / std::pow(double(kSeedSpacing) * radius, 3));
        ctx.progress("grains: level sets", 0.0);
        auto snow = std::make_shared<LevelSetSdf>(snow_pos, snow_idx, voxel, band_voxels);
        snow->bounds(lo, hi);
        region = snow;
        gather_host(ctx.meshes(), 0, SNOWFX_MESH_OCCLUDER, lo, hi, radius, host_pos, host_idx);
        if (!host_idx.empty()) {
            auto ls = std::make_shared<LevelSetSdf>(host_pos, host_idx, voxel, band_voxels);
            ls->bounds(host_lo, host_hi);
            host = ls;
        }
    }

    auto seeds = seed_grains(*region, lo, hi, radius, ctx.seed(), size_t(max_grains));
    ctx.log(SNOWFX_LOG_INFO, "grains: seeded " + std::to_string(seeds.size()) + " grains of radius " + str(radius));

    GrainSolver solver(s, host);
    solver.reserve(seeds.size());
    for (auto& g : seeds) solver.add_grain(glm::vec3(g), g.w);
    ctx.progress("grains: relaxing the seeds", 0.0);
    const float overlap = solver.relax_overlaps(kRelaxPasses, kRelaxIterations);
    out.stats.push_back({"seed_overlap", double(overlap), ""});

    // Grains past the host's box (below it, or beside it by more than a few
    // radii) are in free fall with nothing left to land on: dropped.
    const float inf = std::numeric_limits<float>::max();
    const glm::vec3 keep_lo = host ? host_lo - 4 * radius : glm::vec3(-inf);
    const glm::vec3 keep_hi = host ? glm::vec3(host_hi.x + 4 * radius, inf, host_hi.z + 4 * radius) : glm::vec3(inf);
    const float dt = float(1.0 / (ctx.fps() * substeps));
    size_t lost = 0;
    double settled = -1;
    SubstepStats last;
    for (int f = 0; f < frames; ++f) {
        for (int k = 0; k < substeps; ++k) {
            ctx.check_cancel();
            last = solver.substep(dt);
        }
        lost += solver.remove_outside(keep_lo, keep_hi);
        if (settled < 0 && last.sleeping >= kSettledFraction * double(solver.size())) settled = (f + 1) / ctx.fps();
        ctx.progress("grains: settling", double(f + 1) / frames);
    }

    OutPoints pts;
    pts.name = "grains";
    pts.material = p.get_string("material");
    pts.xyzr.reserve(solver.size());
    double volume = 0;
    for (size_t i = 0; i < solver.size(); ++i) {
        float r = solver.radii()[i];
        pts.xyzr.emplace_back(solver.positions()[i], r);
        volume += 4.0 / 3.0 * M_PI * double(r) * r * r;
    }
    if (p.get_bool("fuse_mesh")) {
        ctx.progress("grains: fusing", 0.0);
        FusedMesh fused = fuse_grains(pts.xyzr, 0.5f * radius, radius, host.get());
        OutMesh m;
        m.name = "grains:fused";
        m.material = "snow";
        m.positions = std::move(fused.positions);
        m.normals = std::move(fused.normals);
        m.indices = std::move(fused.indices);
        m.attributes.push_back({"snow_depth", 1, std::move(fused.snow_depth)});
        out.meshes.push_back(std::move(m));
    }
    const size_t count = pts.xyzr.size();
    out.points.push_back(std::move(pts));
    out.stats.push_back({"grain_count", double(count), ""});
    out.stats.push_back({"grains_seeded", double(seeds.size()), ""});
    out.stats.push_back({"grains_lost", double(lost), ""});
    out.stats.push_back({"sleeping_fraction", count ? double(last.sleeping) / double(count) : 0.0, ""});
    out.stats.push_back({"simulated_time_s", frames / ctx.fps(), "s"});
    out.stats.push_back({"settled_time_s", settled, "s"});
    out.stats.push_back({"max_speed", double(last.max_speed), "m/s"});
    out.stats.push_back({"grain_volume_m3", volume, "m^3"});
}

}  // namespace

Generator make_grains_generator() {
    Generator g;
    g.id = "grains";
    g.doc = "Fills a closed snow volume with grains and settles them on the host with position-based dynamics.";
    g.params = all_params();
    g.run = run_grains;
    return g;
}

static const Registrar registrar(make_grains_generator());

}  // namespace snowfx::grains
