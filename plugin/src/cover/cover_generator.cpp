// Generator "cover": the snow layer on every target mesh as a closed mesh
// with per-vertex snow_depth (see settings.cpp for the parameters, and
// mold/ for the volume-molded version of the same coverage).
//
// Inputs: meshes flagged SNOWFX_MESH_TARGET receive snow (per-vertex "mask"
// attribute optional); every target and every SNOWFX_MESH_OCCLUDER blocks it.
// Outputs: one mesh "cover:<target name>" per covered target (material
// "snow"), closed, 2-manifold and outward; stats snow_mass_kg (on the
// targets at the end), swe_mm (mass over the horizontal projection of the
// targets' upward faces), snow_volume_m3, the mass balance
// mass_deposited_kg = mass_retained_kg (on the target it fell on) +
// mass_landed_kg (slid or fell onto another target) + mass_left_kg (fell off
// every target), mass_balance_error (relative, rounding only),
// sample_spacing_m, max_thickness_m (the largest slope-normal snow thickness
// on any vertex).
#include "cover/cover_mesh.h"
#include "cover/coverage.h"

#include <algorithm>

namespace snowfx::plugin::cover {
namespace {

void add_coverage_stats(const Coverage& cov, const CoverSettings& s, Output& out) {
    const double on = cov.mass_on_targets_kg();
    out.stats.push_back({"snow_mass_kg", on, "kg"});
    out.stats.push_back({"swe_mm", cov.horizontal_area_m2 > 0 ? on / cov.horizontal_area_m2 : 0.0, "mm"});
    out.stats.push_back({"snow_volume_m3", on / s.density, "m^3"});
    out.stats.push_back({"mass_deposited_kg", cov.mass_deposited_kg, "kg"});
    out.stats.push_back({"mass_retained_kg", cov.mass_retained_kg, "kg"});
    out.stats.push_back({"mass_landed_kg", cov.mass_landed_kg, "kg"});
    out.stats.push_back({"mass_left_kg", cov.mass_left_kg, "kg"});
    const double balance = cov.mass_deposited_kg - on - cov.mass_left_kg;
    out.stats.push_back({"mass_balance_error", cov.mass_deposited_kg > 0 ? balance / cov.mass_deposited_kg : 0.0, ""});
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
        // The ground's cover runs on to a foot standing on it (meet_host).
        OutMesh m = closed_cover_mesh(c, mesh_min_thickness(s), {}, /*meet_host=*/true);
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
