// Coverage: where the snow lies and how thick, on the resampled surface of
// every target mesh. The result of the cover pipeline, and the input of the
// mold (mold/mold.h) and of anything else that needs the snow layer.
#pragma once

#include "abi/generator.h"
#include "core/ray_scene.h"
#include "cover/settings.h"
#include "cover/snow_route.h"

namespace snowfx::plugin::cover {

// One target's covered surface: the target, welded and resampled so that no
// edge is longer than the sample spacing, with the snow on every vertex.
struct CoveredSurface {
    std::string name;
    uint32_t object_id = 0;
    std::vector<glm::vec3> positions, normals;  // world space, unit (area-weighted) vertex normals
    // Per vertex, the normal of the incident face that faces up the most: the
    // face the snow rests on. At a sharp rim (a plate's top edge) that is the
    // top, not the 45-degree average; flux and repose use it.
    std::vector<glm::vec3> support;
    std::vector<uint32_t> indices;
    std::vector<double> area;        // per-vertex area (m^2)
    std::vector<float> mask;         // feathered paint mask, 0..1
    std::vector<float> exposure;     // flux factor: visible fall flux relative to an open surface facing the fall
    std::vector<double> deposit;     // slope-normal thickness deposited, before stability (m)
    std::vector<double> thickness;   // final slope-normal thickness (m)
    // 1 where the vertex lies inside a solid (straight up from it the first
    // surface is met from behind): a statue's foot stands on it. The mesh
    // carries the snow beside the foot up to it (cover_mesh.h). Known only
    // where that mesh asks (mark_inside); 0 elsewhere.
    std::vector<uint8_t> inside;
    double landed_kg = 0;            // snow on this target that fell on another one first
    // Samples with exposure 0 that the settling put loose snow on, with the
    // route it came by (snow_route.h); empty without stability.
    std::vector<RoutedSnow> dark_routes;
};

// Mass balance: deposited = retained + landed + left (to rounding).
struct Coverage {
    std::vector<CoveredSurface> surfaces;
    double sample_spacing = 0;     // used (m)
    double mass_deposited_kg = 0;  // after occlusion, mask and wind, before stability
    double mass_retained_kg = 0;   // at the end on the target it fell on
    double mass_landed_kg = 0;     // at the end on another target (slid or fell onto it)
    double mass_left_kg = 0;       // fell off every target (onto a non-target occluder or nothing)
    double horizontal_area_m2 = 0; // horizontal projection of the upward-facing target area
    std::vector<std::pair<std::string, double>> stage_seconds;  // wall time per stage (for bench/)
    double mass_on_targets_kg() const { return mass_retained_kg + mass_landed_kg; }
};

// What the settling of loose snow did with it (kg).
struct Settled {
    double landed_kg = 0;  // came to rest on another target than the one it started on
    double left_kg = 0;    // fell off every target
};

// The whole deployment: resampling, mask, occlusion and flux, wind, stability.
// `ctx` (may be null) gives progress and cancel.
Coverage compute_coverage(const std::vector<InputMesh>& meshes, const CoverSettings& s, const Context* ctx);

// --- the steps, exposed for tests ---------------------------------------------
// Welds and resamples every SNOWFX_MESH_TARGET mesh; reads and feathers its mask.
// The vertex count is estimated first and refused over the memory limit
// (require_memory, naming sample_spacing or max_samples); `ctx` (may be
// null) also gives cancel.
std::vector<CoveredSurface> resample_targets(const std::vector<InputMesh>& meshes, const CoverSettings& s,
                                             double& spacing_used, const Context* ctx = nullptr);
// The ray scene: every resampled target (geometry i = surfaces[i]), then every
// other mesh flagged SNOWFX_MESH_OCCLUDER.
void build_occluder_scene(core::RayScene& scene, const std::vector<CoveredSurface>& surfaces,
                          const std::vector<InputMesh>& meshes);
// Flux factor per vertex (writes `exposure`), by ray casting when s.occlusion.
void compute_exposure(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                      double scene_scale, const Context* ctx);
// Faces thinner than this are left out of the cover route's mesh
// (cover_generator.cpp): 1 % of the flat-ground depth.
inline double mesh_min_thickness(const CoverSettings& s) { return 1e-2 * s.depth; }
// Writes `inside` (after the final thickness is known) where
// closed_cover_mesh(c, mesh_min_thickness(s), {}, true) reads it: at vertices
// without snow in a triangle with a covered vertex; 0 everywhere else.
void mark_inside(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                 double scene_scale);
// Wind drift: rescales `deposit`, conserving its mass exactly.
void apply_wind(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                double scene_scale);
// Angle of repose: fills `thickness` from `deposit` (and each surface's
// landed_kg); returns where the snow that moved went.
Settled apply_stability(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                        double spacing, double scene_scale, const Context* ctx);

// The redistribution half of apply_stability (settle.cpp). `loose_kg[i][v]`
// is mobile snow (kg) at vertex v of surfaces[i], lying on top of the fixed
// `thickness`; it slides down faces it rests on, falls where the surface
// turns under or ends, lands on what lies below (this target, another, or
// none) and settles at the angle of repose, never where the fall cone is
// blocked unless it fell there from directly above; the settled snow is
// added to `thickness` (and landed_kg). Needs `exposure` (0 = blocked cone).
Settled settle_loose_snow(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                          double spacing, double scene_scale, std::vector<std::vector<double>> loose_kg,
                          const Context* ctx);

// Cohesion (cohesion.cpp): the snow's top smoothed at the depth scale and
// layers too thin to hide the host gathered into patches; moves mass within
// each surface only and conserves it (to rounding).
void apply_cohesion(std::vector<CoveredSurface>& surfaces, const CoverSettings& s, double spacing);

// Snow mass (kg) of per-vertex thicknesses on a surface.
double surface_mass(const CoveredSurface& c, const std::vector<double>& thickness, double density);

}  // namespace snowfx::plugin::cover
