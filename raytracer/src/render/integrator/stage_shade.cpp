// The wavefront's shading stage (b): escaped paths collect the infinite
// lights, a hit collects its emission (with MIS) and the first hit its AOVs,
// each vertex gets its shading frame; then next-event estimation, the light
// samples grouped by light, the BSDF's values and densities grouped by
// material, and the shadow rays queued for (c). Radiance is added in a lone path's order.
#include "render/integrator/lane_groups.h"
#include "render/integrator/path_math.h"
#include "render/integrator/path_stages.h"

namespace snowfx::render {

using path_math::dot;
using path_math::fmadd;

// (b) The live lanes' vertices: the escaped ones end in shade_escapes(), the
// others are shaded (shade()); those that go on are kept in `live` (lane
// order), those that sample a light queued in nee_lanes.
void PathStages::shade_vertices(int depth) {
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
}

// (b) The paths whose ray escaped (in `escaped`) end here: each infinite
// light's radiance and pdf for all of them at once (Light::le_pdf_many),
// added light by light, in the order a lone path adds them.
void PathStages::shade_escapes() {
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
            if (ps.split_exit && fs.infinite_light_pmf[i] == 0) continue;  // the walk's split counted it
            const float light_pdf = fs.infinite_light_pmf[i] * escape_pdf[j];
            const float w = ps.specular ? 1.0f : power_heuristic(ps.prev_pdf, light_pdf);
            ps.r->L = fmadd(ps.beta * w, Le, ps.r->L);
        }
    }
}

// (b) Returns false when the path ends here; escaped paths do not come here.
bool PathStages::shade(PathState& ps, int depth) {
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
        ps.split_exit = false;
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
// evaluations, material by material (eval_light_bsdfs()); the shadow rays
// are queued for (c) in lane order.
void PathStages::sample_lights() {
    const size_t n = nee_lanes.size(), n_lights = fs.lights.size();
    light_samples.resize(n);
    chosen_pmf.resize(n);
    chosen_light.resize(n);
    for (size_t j = 0; j < n; ++j) {
        // The light is chosen by the light sample's first coordinate,
        // rescaled within the light's share (Distribution1D::sample_bin_remap):
        // each light's samples are then a stratified 2D set (measured:
        // docs/peer-noise-sources.md, "Why snowfx's noise fell slower").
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
    eval_light_bsdfs();
    for (size_t j = 0; j < n; ++j) {
        if (!(light_samples[j].pdf > 0)) continue;
        const size_t k = size_t(nee_slot[j]);
        shade_light(paths[size_t(nee_lanes[j])], light_samples[j], chosen_pmf[j], nee_wi[j], batch_f[k], batch_pdf[k]);
    }
}

// (b) The BSDF's value and density towards each light sample of nee_lanes
// (wi in the lane's frame into nee_wi), the lanes grouped by material (a
// counting sort, lane order kept in a group), each group one
// Material::eval_pdf_many call (a rough coat runs eight lanes at a time);
// lanes at a subsurface exit (their lobe is not one of the frame's
// materials) one by one. Lane j's are batch_f, batch_pdf[nee_slot[j]].
void PathStages::eval_light_bsdfs() {
    const size_t n = nee_lanes.size(), n_mat = fs.materials.size();
    const int lone = int(n_mat), none = int(n_mat) + 1;
    nee_wi.resize(n);
    nee_group.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const PathState& ps = paths[size_t(nee_lanes[j])];
        if (!(light_samples[j].pdf > 0)) { nee_group[j] = none; continue; }
        nee_wi[j] = ps.frame.to_local(light_samples[j].wi);
        const size_t m = size_t(ps.hit.material);
        nee_group[j] = m < n_mat && fs.materials[m].get() == ps.mat ? int(m) : lone;
    }
    group_lanes(nee_group, n_mat + 1, &nee_slot, &nee_end);
    batch_refs.resize(n);
    batch_wo.resize(n);
    batch_wi.resize(n);
    batch_f.resize(n);
    batch_pdf.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const PathState& ps = paths[size_t(nee_lanes[j])];
        const size_t k = size_t(nee_slot[j]);
        batch_refs[k] = &ps.hit;
        batch_wo[k] = ps.wo_l;
        batch_wi[k] = nee_wi[j];
    }
    for (size_t g = 0, begin = 0; g < n_mat; ++g) {
        const size_t end = size_t(nee_end[g]);
        if (end > begin)
            fs.materials[g]->eval_pdf_many(int(end - begin), &batch_refs[begin], &batch_wo[begin], &batch_wi[begin],
                                           &batch_f[begin], &batch_pdf[begin]);
        begin = end;
    }
    for (size_t j = 0; j < n; ++j) {
        if (nee_group[j] != lone) continue;
        const PathState& ps = paths[size_t(nee_lanes[j])];
        const size_t k = size_t(nee_slot[j]);
        batch_f[k] = ps.mat->eval_pdf(ps.hit, ps.wo_l, nee_wi[j], &batch_pdf[k]);
    }
}

// (b) The BSDF side of a light sample ls chosen with probability p_select:
// the BSDF's value f_bsdf and density bsdf_pdf towards wi_l (ls.wi in the
// lane's frame), from eval_light_bsdfs().
void PathStages::shade_light(PathState& ps, const LightSample& ls, float p_select, const glm::vec3& wi_l,
                             const glm::vec3& f_bsdf, float bsdf_pdf) {
    const SurfaceHit& hit = ps.hit;
    glm::vec3 f = f_bsdf * std::abs(wi_l.z);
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

// Transmittance of the hazes along a shadow ray.
float PathStages::haze_transmittance(const Ray& r) const {
    float T = 1;
    for (const SnowfallHaze& h : fs.hazes) T *= h.transmittance(r, r.tmax);
    return T;
}

}  // namespace snowfx::render
