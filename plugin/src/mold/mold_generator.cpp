// Generator "mold": the cover pipeline (every "cover" parameter, see
// cover/settings.cpp) followed by the OpenVDB volume mold (mold.h). The
// mold's parameters are described once, in the table below (`snowfx
// generators --markdown`: docs/parameters/generators.md#mold); docs/mold.md
// explains the steps.
//
// Output: one mesh "mold:snow" (material "snow"), watertight, 2-manifold,
// outward, with per-vertex snow_depth (the local cover depth, m). Stats: the
// cover's (mass_deposited_kg = mass_retained_kg + mass_landed_kg + mass_left_kg ...) plus the mold's snow_volume_m3,
// snow_mass_kg and swe_mm (from the mesh volume), mold_points, mold_triangles.
#include "mold/mold.h"
#include "abi/generator.h"
#include "snowfx/common/hash.h"

namespace snowfx::plugin::mold {
namespace {

constexpr auto& num = ParamRow::number;

}  // namespace

std::vector<ParamDef> mold_params() {
    std::vector<ParamDef> t;
    t.push_back(num("voxel_size", SNOWFX_PARAM_FLOAT, 0.01, kMinVoxel, 100, "m",
                    "Level-set voxel size (>= 0.02 mm, OpenVDB's smallest): the detail of the snow surface."));
    t.push_back(num("adaptivity", SNOWFX_PARAM_FLOAT, 0, 0, 1, "", "volumeToMesh adaptivity: fewer triangles where the snow is flat."));
    t.push_back(num("points", SNOWFX_PARAM_INT, 0, 0, 1e9, "", "Spheres scattered on the covered surface; 0 = from point_density."));
    t.push_back(num("point_density", SNOWFX_PARAM_FLOAT, 0, 0, 1e12, "1/m^2", "Spheres per square metre of covered surface; 0 = four per sphere footprint (pi r^2 at the mean depth)."));
    t.push_back(num("point_radius", SNOWFX_PARAM_FLOAT, 0.5, 0, 1, "", "Sphere radius as a fraction of the local snow depth (0 = no spheres)."));
    t.push_back(num("point_jitter", SNOWFX_PARAM_FLOAT, 0.1, 0, 1, "", "Each sphere's top rises by a random fraction (up to this) of the local depth."));
    t.push_back(num("smoothing", SNOWFX_PARAM_FLOAT, 0, 0, 100, "m", "Gaussian smoothing radius of the snow level set; 0 = a quarter of depth."));
    t.push_back(num("noise_amplitude", SNOWFX_PARAM_FLOAT, 0, 0, 100, "m", "fBm displacement of the snow surface (0 = off)."));
    t.push_back(num("noise_frequency", SNOWFX_PARAM_FLOAT, 10, 0, 1e6, "1/m", "fBm base frequency."));
    t.push_back(num("clump_amplitude", SNOWFX_PARAM_FLOAT, 0, 0, 100, "m", "Worley clump displacement (0 = off)."));
    t.push_back(num("clump_frequency", SNOWFX_PARAM_FLOAT, 5, 0, 1e6, "1/m", "Worley clump cells per metre."));
    t.push_back(num("noise_seed", SNOWFX_PARAM_INT, 0, 0, 1e9, "", "Mixed with the generate seed for the scatter and the noise."));
    t.push_back(num("depth_limit", SNOWFX_PARAM_FLOAT, 0, 0, 1e6, "m", "Depths beyond this (a bad cover) are clamped with a warning; 0 = 10 x depth."));
    t.push_back(num("memory_limit_gb", SNOWFX_PARAM_FLOAT, 16, 0, 1e6, "GB", "Refuse a mold whose estimated peak memory exceeds this (0 = no limit)."));
    t.push_back(ParamRow::text("vdb_path", SNOWFX_PARAM_STRING, "",
                               "If set, also write the snow level set there: an OpenVDB file with one level-set "
                               "FloatGrid 'snow' (voxel_size, metres; temp file + rename). Not written on a host cache hit."));
    return t;
}

MoldSettings mold_settings(const Params& p, uint64_t seed) {
    MoldSettings s;
    s.voxel_size = p.get_float("voxel_size");
    check_voxel_size(s.voxel_size);
    s.adaptivity = p.get_float("adaptivity");
    s.points = p.get_int("points");
    s.point_density = p.get_float("point_density");
    s.point_radius = p.get_float("point_radius");
    s.point_jitter = p.get_float("point_jitter");
    s.smoothing = p.get_float("smoothing");
    s.noise_amplitude = p.get_float("noise_amplitude");
    s.noise_frequency = p.get_float("noise_frequency");
    s.clump_amplitude = p.get_float("clump_amplitude");
    s.clump_frequency = p.get_float("clump_frequency");
    s.seed = seed ^ (uint64_t(p.get_int("noise_seed")) * common::kSplitMixGamma);
    s.depth_limit = p.get_float("depth_limit");
    s.memory_limit_gb = p.get_float("memory_limit_gb");
    s.vdb_path = p.get_string("vdb_path");
    return s;
}

namespace {

void run_mold(const Context& ctx, const Params& p, Output& out) {
    cover::CoverSettings cs = cover::cover_settings(p, ctx.seed());
    MoldSettings ms = mold_settings(p, ctx.seed());
    cover::Coverage cov = cover::compute_coverage(ctx.meshes(), cs, &ctx);
    MoldResult r = build_mold(cov, ctx.meshes(), ms, cs.depth, &ctx);
    const double mass = r.volume_m3 * cs.density;
    out.stats.push_back({"snow_volume_m3", r.volume_m3, "m^3"});
    out.stats.push_back({"snow_mass_kg", mass, "kg"});
    out.stats.push_back({"swe_mm", cov.horizontal_area_m2 > 0 ? mass / cov.horizontal_area_m2 : 0.0, "mm"});
    out.stats.push_back({"cover_mass_kg", cov.mass_on_targets_kg(), "kg"});
    out.stats.push_back({"mass_deposited_kg", cov.mass_deposited_kg, "kg"});
    out.stats.push_back({"mass_retained_kg", cov.mass_retained_kg, "kg"});
    out.stats.push_back({"mass_landed_kg", cov.mass_landed_kg, "kg"});
    out.stats.push_back({"mass_left_kg", cov.mass_left_kg, "kg"});
    out.stats.push_back({"mold_points", double(r.point_count), ""});
    out.stats.push_back({"mold_triangles", double(r.mesh.indices.size() / 3), ""});
    out.stats.push_back({"mold_clamped_vertices", double(r.clamped_vertices), ""});
    if (!r.mesh.indices.empty()) out.meshes.push_back(std::move(r.mesh));
}

Generator make_mold() {
    Generator g;
    g.id = "mold";
    g.doc = "Snow cover (every 'cover' parameter) molded into a watertight volume with OpenVDB: snow prisms and "
            "scattered spheres fused, the host subtracted, smoothed, fBm/Worley noise, meshed with snow_depth.";
    g.params = cover::cover_params();
    for (auto& d : mold_params()) g.params.push_back(d);
    g.run = run_mold;
    return g;
}

const Registrar registrar(make_mold());

}  // namespace
}  // namespace snowfx::plugin::mold
