// The wavefront's ray stages: (a) the closest-hit rays of a bounce (camera
// rays as 16-ray packets, later rays one by one), their hit records built
// after all were cast; (a') the distant snowfall's flakes met on the way;
// (c) the queued shadow rays (the first hits' sun rays as packets). Rays are
// counted and logged (g_ray_log) as cast, in lane order.
#include "render/integrator/path_math.h"
#include "render/integrator/path_stages.h"

#include <algorithm>

namespace snowfx::render {

using path_math::fmadd;

namespace {

// The queued estimate of an unoccluded shadow ray.
void add_light(PathState& ps) { ps.r->L += ps.shadow_L; }

}  // namespace

// (a) Camera rays: packets of 16 lanes (blocks) or one by one.
void PathStages::intersect_camera(int n, bool blocks) {
    if (!blocks) { intersect_rays(); return; }
    Ray rays[RenderGeometry::kPacket];
    bool active[RenderGeometry::kPacket], found[RenderGeometry::kPacket];
    EmbreeHit eh[RenderGeometry::kPacket];
    size_t li = 0;  // live is sorted: walk it alongside the blocks
    for (int b = 0; b < n; b += RenderGeometry::kPacket) {
        bool any = false;
        for (int k = 0; k < RenderGeometry::kPacket; ++k) {
            active[k] = li < live.size() && live[li] == b + k;
            if (!active[k]) continue;
            any = true;
            ++li;
            PathState& ps = paths[size_t(b + k)];
            cast(ps, ps.ray, false);
            rays[k] = ps.ray;
        }
        if (!any) continue;
        geo.intersect_packet_embree(rays, active, eh, found);
        for (int k = 0; k < RenderGeometry::kPacket; ++k) {
            if (!active[k]) continue;
            PathState& ps = paths[size_t(b + k)];
            ps.found = found[k];
            if (!found[k]) continue;
            ps.embree_hit = eh[k];
            geo.prefetch_hit(eh[k]);
        }
    }
    for (int i : live) {
        PathState& ps = paths[size_t(i)];
        if (ps.found) build_hit(ps);
    }
}

// The hit of ps's ray, with its pixel-cone footprint.
void PathStages::build_hit(PathState& ps) {
    geo.build_hit(ps.embree_hit, ps.ray, &ps.hit);
    if (ps.cone_spread > 0) ps.hit.footprint = fmadd(ps.cone_spread, ps.hit.t, ps.cone_width);
}

// (a) Later bounces: one ray at a time (packets of these incoherent rays
// are slower than single rays, measured); each hit's record prefetched as
// soon as Embree returns it and all hits built after all rays are cast.
void PathStages::intersect_rays() {
    for (int i : live) {
        PathState& ps = paths[size_t(i)];
        if (ps.at_exit) continue;
        cast(ps, ps.ray, false);
        ps.found = geo.intersect_embree(ps.ray, &ps.embree_hit);
        if (ps.found) geo.prefetch_hit(ps.embree_hit);
    }
    for (int i : live) {
        PathState& ps = paths[size_t(i)];
        if (!ps.at_exit && ps.found) build_hit(ps);
    }
}

// (a') Distant snowfall (snowfall_haze.h): a closest-hit ray crossing a
// haze draws one dimension for it, and may be scattered there by one of
// its flakes before its hit or escape; a scattered ray draws one more to
// pick the flake, whose surface becomes the ray's hit.
void PathStages::scatter_in_hazes() {
    for (int i : live) {
        PathState& ps = paths[size_t(i)];
        if (ps.at_exit) continue;
        const float tmax = ps.found ? ps.hit.t : ps.ray.tmax;
        float t_hit = tmax;
        int chosen = -1;
        float t0[2], t1[2];
        for (size_t h = 0; h < fs.hazes.size(); ++h) {
            if (fs.hazes[h].intervals(ps.ray, tmax, t0, t1) == 0) continue;
            const float u = ps.sampler->get1d();
            float t;
            if (fs.hazes[h].sample_distance(ps.ray, t_hit, u, &t)) {
                t_hit = t;
                chosen = int(h);
            }
        }
        if (chosen < 0) continue;
        fs.hazes[size_t(chosen)].flake_hit(ps.ray, t_hit, ps.sampler->get1d(), &ps.hit);
        ps.found = true;
    }
}

// (c) packets: the first hits' shadow rays towards a coherent light (the
// sun), per block of camera rays, are one Embree packet; the rest single.
void PathStages::occlude(bool packets) {
    constexpr int kP = RenderGeometry::kPacket;
    Ray rays[kP];
    bool active[kP], occluded[kP];
    size_t q = 0;
    while (q < shadow_queue.size()) {
        // The queue is in lane order: [q, end) is one block's.
        const int block = shadow_queue[q] / kP;
        size_t end = q;
        int coherent = 0;
        while (end < shadow_queue.size() && shadow_queue[end] / kP == block)
            coherent += paths[size_t(shadow_queue[end++])].shadow_coherent;
        if (packets && coherent > 1) {
            std::fill(active, active + kP, false);
            for (size_t j = q; j < end; ++j) {
                PathState& ps = paths[size_t(shadow_queue[j])];
                if (!ps.shadow_coherent) continue;
                const int k = shadow_queue[j] % kP;
                active[k] = true;
                rays[k] = ps.shadow;
                cast(ps, ps.shadow, true);
            }
            geo.occluded_packet(rays, active, occluded);
            for (size_t j = q; j < end; ++j) {
                PathState& ps = paths[size_t(shadow_queue[j])];
                if (ps.shadow_coherent && !occluded[shadow_queue[j] % kP]) add_light(ps);
            }
        }
        for (size_t j = q; j < end; ++j) {
            PathState& ps = paths[size_t(shadow_queue[j])];
            if (packets && coherent > 1 && ps.shadow_coherent) continue;
            cast(ps, ps.shadow, true);
            if (!geo.occluded(ps.shadow)) add_light(ps);
        }
        q = end;
    }
    shadow_queue.clear();
}

}  // namespace snowfx::render
