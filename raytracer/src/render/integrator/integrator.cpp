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
//       (Light::sample_many), then the BSDF's value and density each
//       (Material::eval_pdf), the shadow ray and its MIS-weighted
//       contribution queued;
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
#include "render/integrator/integrator.h"

#include "render/integrator/exit_lobe.h"
#include "render/integrator/path_math.h"
#include "render/perf/sampler_batch.h"
#include "render/sampling/sampling.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {
namespace {

// Every product that feeds a sum is spelled (path_math.h).
using path_math::dot;
using path_math::fmadd;
using path_math::normalize;

// A path's starting result, copied from here: building PathResult() in
// place went through a stack temporary whose 16-byte reloads stalled on
// store forwarding (~1.5 % of a render, perf).
const PathResult kNoResult{};

// A counting sort of lanes by group, lane order kept within a group:
// group[j] ∈ [0, n_groups] is lane j's; lane j goes to place slot[j], and
// group g's places end at end[g].
void group_lanes(const std::vector<int>& group, size_t n_groups, std::vector<int>* slot, std::vector<int>* end) {
    const size_t n = group.size();
    end->assign(n_groups + 2, 0);
    slot->resize(n);
    int* e = end->data();
    const int* g = group.data();
    for (size_t j = 0; j < n; ++j) ++e[g[j] + 1];
    for (size_t k = 0; k <= n_groups; ++k) e[k + 1] += e[k];  // e[k]: group k's start
    for (size_t j = 0; j < n; ++j) (*slot)[j] = e[g[j]]++;
}

bool is_black(const glm::vec3& v) { return !(v.x > 0 || v.y > 0 || v.z > 0); }
bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

std::vector<RecordedRay>* g_ray_log = nullptr;

// One path between stages.
struct PathState {
    Ray ray;                    // next closest-hit ray (unless at_exit)
    SurfaceHit hit;             // current vertex (kept across bounces, as a lone path's)
    EmbreeHit embree_hit;       // stage (a): Embree's answer for `ray`
    bool found = false;         // stage (a): `ray` hit something
    const Material* mat = nullptr;
    glm::vec3 beta{1.0f};
    glm::vec3 wo{0.0f};
    bool specular = true;       // previous scattering was a delta lobe (or the camera)
    float prev_pdf = 0;         // solid-angle pdf of the previous BSDF sample
    glm::vec3 prev_p{0.0f};
    bool at_exit = false;       // current vertex is a subsurface exit (already found)
    // The camera pixel's ray cone: spread (rad; 0 once a rough bounce has
    // widened it past tracking) and width at the ray's origin (m).
    float cone_spread = 0, cone_width = 0;
    // Shading frame of the vertex, from (b) to (d).
    Frame frame{glm::vec3(0, 0, 1)};
    glm::vec3 wo_l{0.0f};
    float wo_side = 0;
    // Queued next-event estimate, added in (c) if `shadow` is unoccluded:
    // beta·f·L times the MIS weight over p_select·pdf.
    Ray shadow;
    glm::vec3 shadow_L{0.0f};
    bool shadow_coherent = false;    // towards a coherent light (the sun)
    Sampler* sampler = nullptr;
    PathResult* r = nullptr;
};

struct PathStages {
    const FrameScene& fs;
    const RenderGeometry& geo;
    const int max_depth;
    const bool has_lights;
    float pixel_spread = 0;
    std::vector<PathState> paths;
    std::vector<int> live, next_live, shadow_queue;
    std::vector<int> nee_lanes;            // (b): paths that sample a light
    std::vector<int> roulette_lanes;       // (d): paths that play Russian roulette
    std::vector<Sampler*> draw_samplers;   // draw(): the lanes' samplers
    std::vector<float> u1;                 // draw(): per lane, a 1D then a 2D dimension
    std::vector<glm::vec2> u2;
    std::vector<LightSample> light_samples;  // sample_lights(): per NEE lane
    std::vector<float> chosen_pmf;
    std::vector<int> chosen_light, light_slot, light_end, by_light;  // sample_lights(): lanes grouped by light
    std::vector<const SurfaceHit*> batch_refs;              // sample_lights(): one light's lanes
    std::vector<glm::vec2> batch_u;
    std::vector<LightSample*> batch_out;
    std::vector<int> escaped;                               // shade_escapes(): lanes whose ray left the scene
    std::vector<glm::vec3> escape_dir, escape_Le;
    std::vector<float> escape_pdf;
    std::vector<BSDFSample> bsdf_samples;    // sample_bsdfs(): per live lane, grouped by material
    std::vector<uint8_t> bsdf_sampled;
    std::vector<int> bsdf_group, bsdf_slot, material_end;  // sample_bsdfs(): lanes grouped by material
    std::vector<glm::vec3> batch_wo;             // sample_bsdfs(): one material's lanes
    std::vector<float> batch_uc;

    PathStages(const FrameScene& f, int depth)
        : fs(f), geo(*f.geometry), max_depth(depth), has_lights(!f.lights.empty()) {}

    void cast(PathState& ps, const Ray& ray, bool shadow) {
        ++ps.r->rays;
        if (g_ray_log) g_ray_log->push_back({ray, shadow});
    }

    // The next 1D and 2D dimensions of each of `lanes`' samplers, into u1, u2
    // (a lobe choice and BSDF sample), all at once.
    void draw(const std::vector<int>& lanes) {
        gather_samplers(lanes);
        u2.resize(lanes.size());
        draw_1d_2d(int(lanes.size()), draw_samplers.data(), u1.data(), u2.data());
    }

    // The next 2D dimension of each of `lanes`' samplers, into u2 (a light
    // choice and sample).
    void draw_2d_only(const std::vector<int>& lanes) {
        gather_samplers(lanes);
        u2.resize(lanes.size());
        draw_2d(int(lanes.size()), draw_samplers.data(), u2.data());
    }

    // draw_samplers = the samplers of `lanes`; u1 sized to match.
    void gather_samplers(const std::vector<int>& lanes) {
        draw_samplers.resize(lanes.size());
        u1.resize(lanes.size());
        for (size_t j = 0; j < lanes.size(); ++j) draw_samplers[j] = paths[size_t(lanes[j])].sampler;
    }

    // (a) Camera rays: packets of 16 lanes (blocks) or one by one.
    void intersect_camera(int n, bool blocks) {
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
    void build_hit(PathState& ps) {
        geo.build_hit(ps.embree_hit, ps.ray, &ps.hit);
        if (ps.cone_spread > 0) ps.hit.footprint = fmadd(ps.cone_spread, ps.hit.t, ps.cone_width);
    }

    // (a) Later bounces: one ray at a time (packets of these incoherent rays
    // are slower than single rays, measured); each hit's record prefetched as
    // soon as Embree returns it and all hits built after all rays are cast.
    void intersect_rays() {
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
    void scatter_in_hazes() {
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

    // Transmittance of the hazes along a shadow ray.
    float haze_transmittance(const Ray& r) const {
        float T = 1;
        for (const SnowfallHaze& h : fs.hazes) T *= h.transmittance(r, r.tmax);
        return T;
    }

    // (b) The paths whose ray escaped (in `escaped`) end here: each infinite
    // light's radiance and pdf for all of them at once (Light::le_pdf_many),
    // added light by light, in the order a lone path adds them.
    void shade_escapes() {
        const size_t n = escaped.size();
        if (n == 0) return;
        escape_dir.resize(n);
        escape_Le.resize(n);
        escape_pdf.resize(n);
        for (size_t j = 0; j < n; ++j) escape_dir[j] = paths[size_t(escaped[j])].ray.d;
        for (size_t i = 0; i < fs.infinite_lights.size(); ++i) {
            fs.infinite_lights[i]->le_pdf_many(int(n), escape_dir.data(), escape_Le.data(), escape_pdf.data());
            for (size_t j = 0; j < n; ++j) {
                const glm::vec3& Le = escape_Le[j];
                if (is_black(Le)) continue;
                PathState& ps = paths[size_t(escaped[j])];
                const float light_pdf = fs.infinite_light_pmf[i] * escape_pdf[j];
                const float w = ps.specular ? 1.0f : power_heuristic(ps.prev_pdf, light_pdf);
                ps.r->L = fmadd(ps.beta * w, Le, ps.r->L);
            }
        }
    }

    // (b) Returns false when the path ends here; escaped paths do not come here.
    bool shade(PathState& ps, int depth) {
        PathResult& r = *ps.r;
        // wo is kept in a local and only stored: reading it back from ps just
        // after its piecewise store stalled on store forwarding (perf).
        glm::vec3 wo = ps.wo;
        if (!ps.at_exit) {
            // Closest-hit rays carry unit directions (the camera's, and
            // scatter()'s normalised wi): no square root and divide here.
            const glm::vec3 dir = ps.ray.d;
            const SurfaceHit& hit = ps.hit;  // found: escaped rays went to shade_escapes()
            wo = -dir;
            ps.wo = wo;
            ps.mat = fs.materials[size_t(hit.material)].get();
            if (depth == 0) {
                r.hit = true;
                r.albedo = ps.mat->albedo(hit);
                r.normal = hit.ns;
                r.depth = hit.t;  // unit direction: t is the distance
                r.object_id = hit.object_id;
            }
            const glm::vec3 Le = ps.mat->emission();
            if (!is_black(Le) && dot(wo, hit.ng) > 0) {
                float w = 1;
                const AreaLight* al = hit.object >= 0 ? fs.object_area_light[size_t(hit.object)] : nullptr;
                if (!ps.specular && al)
                    w = power_heuristic(
                        ps.prev_pdf, fs.object_area_light_pmf[size_t(hit.object)] * al->pdf_hit(ps.prev_p, hit));
                r.L = fmadd(ps.beta * w, Le, r.L);
            }
        }
        ps.at_exit = false;
        if (depth >= max_depth) return false;

        const SurfaceHit& hit = ps.hit;
        const Material* mat = ps.mat;
        ps.frame.set(hit.ns);  // in place (Frame::set says why)
        ps.wo_l = ps.frame.to_local(wo);
        ps.wo_side = dot(wo, hit.ng);

        if (has_lights && !mat->is_specular(hit)) nee_lanes.push_back(int(&ps - paths.data()));
        return true;
    }

    // (b) Next-event estimation of the paths in nee_lanes with their light
    // dimensions (u2: light choice and sample), in two passes: first every lane's light sample,
    // light by light (Light::sample_many: a baked sky overlaps its lanes'
    // texel reads), each lane's as a lone path's; then the BSDF
    // evaluations; the shadow rays are queued for (c).
    void sample_lights() {
        const size_t n = nee_lanes.size(), n_lights = fs.lights.size();
        light_samples.resize(n);
        chosen_pmf.resize(n);
        chosen_light.resize(n);
        for (size_t j = 0; j < n; ++j) {
            // The light is chosen by the light sample's first coordinate,
            // rescaled within the light's share (Distribution1D::sample_bin_remap):
            // each light's samples are then a stratified 2D set (measured:
            // docs/peer-comparison.md, "Why snowfx's noise fell slower").
            const int chosen = fs.light_selection->sample_bin_remap(&u2[j].x);
            chosen_pmf[j] = fs.light_pmf[size_t(chosen)];
            chosen_light[j] = chosen_pmf[j] > 0 ? chosen : int(n_lights);  // last: no light to sample
            light_samples[j] = LightSample();  // pdf 0: a failed, black or unchosen sample
        }
        group_lanes(chosen_light, n_lights, &light_slot, &light_end);
        by_light.resize(n);
        for (size_t j = 0; j < n; ++j) by_light[size_t(light_slot[j])] = int(j);
        for (size_t l = 0, begin = 0; l < n_lights; ++l) {
            const size_t end = size_t(light_end[l]), m = end - begin;
            if (m == 0) continue;
            batch_refs.resize(m);
            batch_u.resize(m);
            batch_out.resize(m);
            for (size_t k = 0; k < m; ++k) {
                const int j = by_light[begin + k];
                batch_refs[k] = &paths[size_t(nee_lanes[size_t(j)])].hit;
                batch_u[k] = u2[size_t(j)];
                batch_out[k] = &light_samples[size_t(j)];
            }
            fs.lights[l]->sample_many(int(m), batch_refs.data(), batch_u.data(), batch_out.data());
            for (size_t k = 0; k < m; ++k) {
                LightSample& ls = *batch_out[k];
                if (!(ls.pdf > 0 && !is_black(ls.L))) ls.pdf = 0;
            }
            begin = end;
        }
        for (size_t j = 0; j < n; ++j)
            if (light_samples[j].pdf > 0) shade_light(paths[size_t(nee_lanes[j])], light_samples[j], chosen_pmf[j]);
    }

    // (b) The BSDF side of a light sample ls chosen with probability p_select.
    void shade_light(PathState& ps, const LightSample& ls, float p_select) {
        const SurfaceHit& hit = ps.hit;
        const glm::vec3 wi_l = ps.frame.to_local(ls.wi);
        float bsdf_pdf;  // with the value: one call shares their work (and its misses)
        glm::vec3 f = ps.mat->eval_pdf(hit, ps.wo_l, wi_l, &bsdf_pdf) * std::abs(wi_l.z);
        // Shading and geometric normals must agree on the side of wi (no leaks).
        const bool reflect_geo = dot(ls.wi, hit.ng) * ps.wo_side > 0;
        const bool reflect_sh = wi_l.z * ps.wo_l.z > 0;
        if (reflect_geo != reflect_sh) f = glm::vec3(0);
        if (is_black(f)) return;
        if (ls.infinite) spawn_ray(hit, ls.wi, &ps.shadow);
        else spawn_ray_to(hit, ls.p, &ps.shadow);
        // The MIS weight before the shadow ray: computing it for occluded rays
        // too costs a few flops; keeping the BSDF's inputs until (c) cost loads.
        const float light_pdf = p_select * ls.pdf;
        const float w = ls.delta ? 1.0f : power_heuristic(light_pdf, bsdf_pdf);
        ps.shadow_L = ps.beta * f * ls.L * (w / light_pdf);
        if (!fs.hazes.empty()) ps.shadow_L *= haze_transmittance(ps.shadow);
        ps.shadow_coherent = ls.coherent;
        shadow_queue.push_back(int(&ps - paths.data()));
    }

    // The queued estimate of an unoccluded shadow ray.
    static void add_light(PathState& ps) { ps.r->L += ps.shadow_L; }

    // (c) packets: the first hits' shadow rays towards a coherent light (the
    // sun), per block of camera rays, are one Embree packet; the rest single.
    void occlude(bool packets) {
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

    // (d) Returns false when the path ends here; past depth 2 the path is
    // queued in roulette_lanes for roulette() to decide.
    // bs, sampled: the path's BSDF sample and whether there is one (sample_bsdfs()).
    bool scatter(PathState& ps, int depth, const BSDFSample& bs, bool sampled) {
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
                ps.cone_spread = 0;  // light leaves the walk diffusely
                SurfaceHit entry = hit;
                if (ps.wo_side < 0) { entry.ng = -entry.ng; entry.ns = -entry.ns; }
                const SubsurfaceExit ex = ss->walk(entry, wi, sampler, *tracer);
                r.rays += uint64_t(ex.bounces) + 1;
                if (!ex.exited) return false;
                ps.beta *= ex.weight;
                if (!is_finite(ps.beta)) { r.L = ps.beta; return false; }
                if (is_black(ps.beta)) return false;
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

    // (d) The BSDF samples of all live paths with their dimensions (u1, u2),
    // before the rest of scatter(): the lanes grouped by material (a counting
    // sort, lane order kept in a group), each group one Material::sample_many
    // call (a rough coat runs its lanes in SIMD); lanes at a subsurface exit
    // (their lobe is not one of the frame's materials) last, one by one. Lane
    // j's sample is bsdf_samples[bsdf_slot[j]].
    void sample_bsdfs() {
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

    // (d) Russian roulette of the paths in roulette_lanes, their 1D dimensions
    // drawn all at once; survivors (in lane order) are appended to next_live.
    // A path goes on with probability min(1, sqrt(max component of beta)), as
    // in Cycles. pbrt-v4's min(1, max component) keeps a path that met the
    // dragon's bronze (albedo 0.32) one time in three and triples the light it
    // gathers later, mostly from the bright snow: on the covered dragon the
    // square root keeps 57 % of them for 1 % more rays and lowers the bronze's
    // variance by a quarter (docs/peer-comparison.md).
    void roulette() {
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

    void trace(int n, const Ray* camera_rays, const bool* active, Sampler* const* samplers, bool camera_blocks,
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
            next_live.clear();
            nee_lanes.clear();
            escaped.clear();
            for (int i : live) {
                const PathState& ps = paths[size_t(i)];
                if (!ps.at_exit && !ps.found) escaped.push_back(i);
            }
            shade_escapes();
            for (int i : live) {
                PathState& ps = paths[size_t(i)];
                if ((ps.at_exit || ps.found) && shade(ps, depth)) next_live.push_back(i);
            }
            live.swap(next_live);
            draw_2d_only(nee_lanes);
            sample_lights();
            occlude(depth == 0 && camera_blocks);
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
    }
};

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
