// The wavefront's scattering stage (d): the BSDF dimensions of all live
// paths drawn at once, their BSDF samples grouped by material (one batched
// call per material), then per path the next direction, the subsurface walk
// and the next ray, and Russian roulette for the paths past depth 2.
#include "render/integrator/exit_lobe.h"
#include "render/integrator/lane_groups.h"
#include "render/integrator/path_math.h"
#include "render/integrator/path_stages.h"
#include "render/perf/sampler_batch.h"

#include <algorithm>

namespace snowfx::render {

using path_math::dot;
using path_math::normalize;

// (d) The live lanes' next bounce: their BSDF samples (sample_bsdfs()), then
// per lane scatter(); the paths that go on are kept in `live`, lane order.
void PathStages::scatter_all(int depth) {
    draw(live);
    next_live.clear();
    roulette_lanes.clear();
    sample_bsdfs();
    // Paths past roulette depth go to roulette_lanes instead of next_live
    // (a subsurface exit skips roulette, as a lone path's).
    for (size_t j = 0; j < live.size(); ++j) {
        PathState& ps = paths[size_t(live[j])];
        const size_t queued = roulette_lanes.size();
        const size_t k = size_t(bsdf_slot[j]);
        if (scatter(ps, depth, bsdf_samples[k], bsdf_sampled[k]) && roulette_lanes.size() == queued)
            next_live.push_back(live[j]);
    }
    const size_t exits = next_live.size();
    roulette();
    // Back to lane order (the ray log relies on it).
    std::inplace_merge(next_live.begin(), next_live.begin() + std::ptrdiff_t(exits), next_live.end());
    live.swap(next_live);
}

// The next 1D and 2D dimensions of each of `lanes`' samplers, into u1, u2
// (a lobe choice and BSDF sample), all at once.
void PathStages::draw(const std::vector<int>& lanes) {
    gather_samplers(lanes);
    u2.resize(lanes.size());
    draw_1d_2d(int(lanes.size()), draw_samplers.data(), u1.data(), u2.data());
}

// The next 2D dimension of each of `lanes`' samplers, into u2 (a light
// choice and sample).
void PathStages::draw_2d_only(const std::vector<int>& lanes) {
    gather_samplers(lanes);
    u2.resize(lanes.size());
    draw_2d(int(lanes.size()), draw_samplers.data(), u2.data());
}

// draw_samplers = the samplers of `lanes`; u1 sized to match.
void PathStages::gather_samplers(const std::vector<int>& lanes) {
    draw_samplers.resize(lanes.size());
    u1.resize(lanes.size());
    for (size_t j = 0; j < lanes.size(); ++j) draw_samplers[j] = paths[size_t(lanes[j])].sampler;
}

// (d) The BSDF samples of all live paths with their dimensions (u1, u2),
// before the rest of scatter(): the lanes grouped by material (a counting
// sort, lane order kept in a group), each group one Material::sample_many
// call (a rough coat runs its lanes in SIMD); lanes at a subsurface exit
// (their lobe is not one of the frame's materials) last, one by one. Lane
// j's sample is bsdf_samples[bsdf_slot[j]].
void PathStages::sample_bsdfs() {
    const size_t n = live.size(), n_mat = fs.materials.size();
    bsdf_samples.resize(n);
    bsdf_sampled.resize(n);
    bsdf_group.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const PathState& ps = paths[size_t(live[j])];
        const size_t m = size_t(ps.hit.material);
        bsdf_group[j] = m < n_mat && fs.materials[m].get() == ps.mat ? int(m) : int(n_mat);
    }
    group_lanes(bsdf_group, n_mat, &bsdf_slot, &material_end);
    batch_refs.resize(n);
    batch_wo.resize(n);
    batch_uc.resize(n);
    batch_u.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const PathState& ps = paths[size_t(live[j])];
        const size_t k = size_t(bsdf_slot[j]);
        batch_refs[k] = &ps.hit;
        batch_wo[k] = ps.wo_l;
        batch_uc[k] = u1[j];
        batch_u[k] = u2[j];
    }
    for (size_t g = 0, begin = 0; g < n_mat; ++g) {
        const size_t end = size_t(material_end[g]);
        if (end > begin)
            fs.materials[g]->sample_many(int(end - begin), &batch_refs[begin], &batch_wo[begin], &batch_uc[begin],
                                         &batch_u[begin], &bsdf_samples[begin], &bsdf_sampled[begin]);
        begin = end;
    }
    for (size_t j = 0; j < n; ++j) {
        if (bsdf_group[j] != int(n_mat)) continue;
        const PathState& ps = paths[size_t(live[j])];
        const size_t k = size_t(bsdf_slot[j]);
        bsdf_sampled[k] = ps.mat->sample(ps.hit, ps.wo_l, u1[j], u2[j], &bsdf_samples[k]);
    }
}

// (d) Returns false when the path ends here; past depth 2 the path is
// queued in roulette_lanes for roulette() to decide.
// bs, sampled: the path's BSDF sample and whether there is one (sample_bsdfs()).
bool PathStages::scatter(PathState& ps, int depth, const BSDFSample& bs, bool sampled) {
    PathResult& r = *ps.r;
    Sampler& sampler = *ps.sampler;
    const SurfaceHit& hit = ps.hit;
    if (!sampled) return false;
    const glm::vec3 wi = normalize(ps.frame.to_world(bs.wi));
    if ((dot(wi, hit.ng) * ps.wo_side > 0) != (bs.wi.z * ps.wo_l.z > 0)) return false;
    ps.beta *= bs.weight;
    // A NaN/Inf weight poisons the sample: hand it to the film, which counts
    // it and keeps it out of the image (never hide it as black).
    if (!is_finite(ps.beta)) { r.L = ps.beta; return false; }
    ps.specular = bs.specular;
    ps.prev_pdf = bs.pdf;
    ps.prev_p = hit.p;
    if (is_black(ps.beta)) return false;

    // Entering an object with a random walk inside.
    // A rough lobe widens the pixel's cone past tracking; a delta lobe
    // carries it on (width at the new origin, same spread).
    if (bs.specular) ps.cone_width = hit.footprint;
    else ps.cone_spread = 0;
    if (const Subsurface* ss = ps.mat->subsurface(); ss && dot(wi, hit.ng) * ps.wo_side < 0) {
        auto tracer = geo.object_tracer(hit);
        if (tracer) {
            tracer->path_depth = depth;
            ps.cone_spread = 0;  // light leaves the walk diffusely
            SurfaceHit entry = hit;
            if (ps.wo_side < 0) { entry.ng = -entry.ng; entry.ns = -entry.ns; }
            const SubsurfaceExit ex = ss->walk(entry, wi, sampler, *tracer);
            r.rays += uint64_t(ex.bounces) + 1 + uint64_t(ex.split_rays);
            if (!ex.exited) return false;
            ps.beta *= ex.weight;
            if (!is_finite(ps.beta)) { r.L = ps.beta; return false; }
            if (is_black(ps.beta)) return false;
            // A split exit (subsurface.h): its sky is added here, not by the exit lobe's ray.
            ps.split_exit = ex.split_rays > 0 && fs.hazes.empty();
            if (ps.split_exit && depth + 1 < max_depth) r.L = path_math::fmadd(ps.beta, ex.split_L, r.L);
            ps.hit = ex.hit;
            ps.hit.footprint = 0;
            ps.mat = ex.exit_lobe ? ex.exit_lobe : &kLambertianExit;
            ps.wo = ps.hit.ng;
            ps.at_exit = true;
            ps.specular = false;
            return true;
        }
    }

    // The ray is spawned before roulette decides (it is dropped if the path ends).
    spawn_ray(hit, wi, &ps.ray);
    if (depth >= 2) roulette_lanes.push_back(int(&ps - paths.data()));
    return true;
}

// (d) Russian roulette of the paths in roulette_lanes, their 1D dimensions
// drawn all at once; survivors (in lane order) are appended to next_live.
// A path goes on with probability min(1, sqrt(max component of beta)), as
// in Cycles. pbrt-v4's min(1, max component) keeps a path that met the
// dragon's bronze (albedo 0.32) one time in three and triples the light it
// gathers later, mostly from the bright snow: on the covered dragon the
// square root keeps 57 % of them for 1 % more rays and lowers the bronze's
// variance by a quarter (docs/peer-noise-sources.md, "Where the variance was").
void PathStages::roulette() {
    gather_samplers(roulette_lanes);
    draw_1d(int(roulette_lanes.size()), draw_samplers.data(), u1.data());
    for (size_t j = 0; j < roulette_lanes.size(); ++j) {
        PathState& ps = paths[size_t(roulette_lanes[j])];
        const float survive = std::min(1.0f, std::sqrt(max_component(ps.beta)));
        if (!(u1[j] < survive)) continue;
        ps.beta /= survive;
        next_live.push_back(roulette_lanes[j]);
    }
}

}  // namespace snowfx::render
