// Generator "cover": the snow layer on every target mesh as a closed mesh
// with per-vertex snow_depth (see settings.cpp for the parameters, and
// mold/ for the volume-molded version of the same coverage).
//
// Inputs: meshes flagged SNOWFX_MESH_TARGET receive snow (per-vertex "mask"
// attribute optional); every target and every SNOWFX_MESH_OCCLUDER blocks it.
// Outputs: one mesh "cover:<target name>" per covered target (material
// "snow"); stats snow_mass_kg, swe_mm (mass over the horizontal projection of
// the targets' upward faces), snow_volume_m3, mass_deposited_kg, mass_lost_kg
// (slid or fell off every target), sample_spacing_m, max_thickness_m (the
// largest slope-normal snow thickness on any vertex).
#include "cover/cover_mesh.h"
#include "cover/coverage.h"

#include <algorithm>

namespace snowfx::plugin::cover {
namespace {

void add_coverage_stats(const Coverage& cov, const CoverSettings& s, Output& out) {
    out.stats.push_back({"snow_mass_kg", cov.mass_retained_kg, "kg"});
    out.stats.push_back({"swe_mm", cov.horizontal_area_m2 > 0 ? cov.mass_retained_kg / cov.horizontal_area_m2 : 0.0, "mm"});
    out.stats.push_back({"snow_volume_m3", cov.mass_retained_kg / s.density, "m^3"});
    out.stats.push_back({"mass_deposited_kg", cov.mass_deposited_kg, "kg"});
    out.stats.push_back({"mass_lost_kg", cov.mass_lost_kg, "kg"});
    out.stats.push_back({"sample_spacing_m", cov.sample_spacing, "m"});
    double deepest = 0;
    for (const auto& c : cov.surfaces)
        for (double t : c.thickness) deepest = std::max(deepest, t);
    out.stats.push_back({"max_thickness_m", deepest, "m"});
}

void run_cover(const Context& ctx, const Params& p, Output& out) {
    CoverSettings s = cover_settings(p, ctx.seed());
    Coverage cov = compute_coverage(ctx.meshes(), s, &ctx);
    for (const auto& c : cov.surfaces) {
        // Faces thinner than 1 % of the flat-ground depth (vertical walls, where
        // h0*cos(tilt) -> 0) are left out of the mesh: a layer that thin lies on
        // the host within ray offsets and z-fights; its mass is still reported.
        OutMesh m = closed_cover_mesh(c, 1e-2 * s.depth);
        if (!m.indices.empty()) out.meshes.push_back(std::move(m));
    }
    add_coverage_stats(cov, s, out);
    ctx.progress("cover", 1.0);
}

Generator make_cover() {
    Generator g;
    g.id = "cover";
    g.doc = "Snow cover on the target meshes: flux-correct depth (depth*cos(tilt)), occlusion by every occluder "
            "inside the fall cone, paint mask, wind drift, angle-of-repose stability; emitted as a closed mesh "
            "with per-vertex snow_depth.";
    g.flags = 0;
    g.params = cover_params();
    g.run = run_cover;
    return g;
}

const Registrar registrar(make_cover());

}  // namespace
}  // namespace snowfx::plugin::cover
