// The cover pipeline: resample the targets, mask, occlusion and flux, wind,
// stability, cohesion; then the snow mass bookkeeping (deposited = retained +
// landed + left).
#include "cover/coverage.h"

#include "core/stage_clock.h"

namespace snowfx::plugin::cover {

Coverage compute_coverage(const std::vector<InputMesh>& meshes, const CoverSettings& s, const Context* ctx) {
    Coverage cov;
    core::StageClock stage{cov.stage_seconds};
    if (ctx) ctx->progress("cover: resampling", 0.0);
    cov.surfaces = resample_targets(meshes, s, cov.sample_spacing, ctx);
    if (ctx) ctx->check_cancel();
    stage("resample");

    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& m : meshes)
        for (const auto& q : m.positions) lo = glm::min(lo, glm::dvec3(q)), hi = glm::max(hi, glm::dvec3(q));
    const double scale = cov.surfaces.empty() ? 1.0 : std::max(glm::length(hi - lo), 1e-9);

    core::RayScene scene;
    build_occluder_scene(scene, cov.surfaces, meshes);
    stage("bvh");
    compute_exposure(cov.surfaces, scene, s, scale, ctx);
    stage("occlusion");
    for (auto& c : cov.surfaces)
        for (size_t v = 0; v < c.positions.size(); ++v) c.deposit[v] = s.depth * c.exposure[v] * c.mask[v];
    apply_wind(cov.surfaces, scene, s, scale);
    stage("wind");
    for (const auto& c : cov.surfaces) cov.mass_deposited_kg += surface_mass(c, c.deposit, s.density);
    const Settled settled = apply_stability(cov.surfaces, scene, s, cov.sample_spacing, scale, ctx);
    if (ctx) ctx->check_cancel();
    stage("stability");
    apply_cohesion(cov.surfaces, s, cov.sample_spacing);
    stage("cohesion");
    mark_inside(cov.surfaces, scene, s, scale);
    stage("inside");
    double on_targets = 0;
    for (const auto& c : cov.surfaces) on_targets += surface_mass(c, c.thickness, s.density);
    cov.mass_landed_kg = settled.landed_kg;
    cov.mass_retained_kg = on_targets - settled.landed_kg;
    cov.mass_left_kg = settled.left_kg;
    for (const auto& c : cov.surfaces) {
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            glm::dvec3 a = c.positions[c.indices[f]], b = c.positions[c.indices[f + 1]], d = c.positions[c.indices[f + 2]];
            double up = 0.5 * glm::cross(b - a, d - a).y;  // signed horizontal projection
            if (up > 0) cov.horizontal_area_m2 += up;
        }
    }
    return cov;
}

}  // namespace snowfx::plugin::cover
