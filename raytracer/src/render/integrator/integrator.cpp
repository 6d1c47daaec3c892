// The path tracer as a wavefront over a batch of paths. One bounce of every
// live path runs as stages, each a tight loop over the live paths:
//   (a) intersect: all closest-hit rays (camera rays as 16-ray packets),
//       each hit's record prefetched as soon as Embree returns it, then all
//       hits built (their cache and TLB misses overlap instead of stalling
//       one by one);
//   (b) shade: the escaped paths' infinite-light radiance with MIS, one
//       pass per light over all of them (Light::le_pdf_many); emission with
//       MIS and the AOVs of the first hit; then next-event estimation for
//       the paths that do it: their light dimensions drawn all at once
//       (sampler_batch.h), then all light samples, light by light
//       (Light::sample_many), then the BSDF's values and densities,
//       material by material (Material::eval_pdf_many: a rough coat eight
//       lanes at a time), the shadow ray and its MIS-weighted contribution
//       queued;
//   (c) occlude: all queued shadow rays (the first hits' sun rays as
//       16-ray packets), unoccluded contributions added;
//   (d) scatter: the BSDF dimensions drawn all at once, then all BSDF
//       samples, then per path the subsurface walk, Russian roulette, next ray.
// Short loops of independent iterations (all light samples, all BSDF
// samples) let the CPU overlap the lanes' cache misses and long dependency
// chains; the baked sky's batches start all their texel reads before using
// one (both measured: docs/renderer.md, "Measured choices").
// A path draws its sampler dimensions in the order a lone path would
// (light 2D in (b), BSDF 1D+2D, walk, roulette in (d); each stage draws
// for all its paths at once) and adds to its radiance in the same order,
// so batching does not change any result. Rays
// are counted and logged (g_ray_log) when cast: per bounce, the batch's
// closest-hit rays in lane order, then its shadow rays in lane order (per
// 4×4 block of camera lanes, packet lanes first at the first bounce).
// The stages are in path_stages.h, defined by concept: the rays in
// stage_intersect.cpp, (b) in stage_shade.cpp, (d) in stage_scatter.cpp.
#include "render/integrator/integrator.h"

#include "render/integrator/path_stages.h"

namespace snowfx::render {
namespace {

// A path's starting result, copied from here: building PathResult() in
// place went through a stack temporary whose 16-byte reloads stalled on
// store forwarding (~1.5 % of a render, perf).
const PathResult kNoResult{};

}  // namespace

std::vector<RecordedRay>* g_ray_log = nullptr;
const char* const kAbSwitch = "";
AbTest g_ab;
thread_local int t_ab_variant = 0;

void PathStages::trace(int n, const Ray* camera_rays, const bool* active, Sampler* const* samplers, bool camera_blocks,
                        PathResult* results) {
    paths.resize(size_t(n));
    live.clear();
    for (int k = 0; k < n; ++k) {
        if (!active[k]) continue;
        results[k] = kNoResult;
        PathState& ps = paths[size_t(k)];  // the fields a path reads before writing them
        ps.ray = camera_rays[k];
        ps.beta = glm::vec3(1.0f);
        ps.specular = true;
        ps.prev_pdf = 0;
        ps.prev_p = glm::vec3(0.0f);
        ps.at_exit = false;
        ps.split_exit = false;
        ps.cone_spread = pixel_spread;
        ps.cone_width = 0;
        ps.sampler = samplers[k];
        ps.r = &results[k];
        live.push_back(k);
    }
    for (int depth = 0; !live.empty(); ++depth) {
        if (depth == 0) intersect_camera(n, camera_blocks);
        else intersect_rays();
        if (!fs.hazes.empty()) scatter_in_hazes();
        shade_vertices(depth);
        draw_2d_only(nee_lanes);
        sample_lights();
        occlude(depth == 0 && camera_blocks);
        scatter_all(depth);
    }
}

PathTracer::PathTracer(const FrameScene& fs, int max_depth) : stages_(std::make_unique<PathStages>(fs, max_depth)) {}
PathTracer::~PathTracer() = default;

void PathTracer::set_pixel_spread(float spread) { stages_->pixel_spread = spread; }

void PathTracer::trace(int n, const Ray* camera_rays, const bool* active, Sampler* const* samplers, bool camera_blocks,
                       PathResult* results) {
    stages_->trace(n, camera_rays, active, samplers, camera_blocks, results);
}

PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth,
                      float pixel_spread) {
    PathTracer tracer(fs, max_depth);
    tracer.set_pixel_spread(pixel_spread);
    const bool active = true;
    Sampler* s = &sampler;
    PathResult r;
    tracer.trace(1, &camera_ray, &active, &s, false, &r);
    return r;
}

}  // namespace snowfx::render
