#include "render/integrator.h"

#include "render/sampling.h"

#include <cmath>

namespace snowfx::render {
namespace {

// Lambertian transmission out of a subsurface exit (local z = outward normal).
class ExitLambert : public Material {
public:
    glm::vec3 eval(const SurfaceHit&, const glm::vec3&, const glm::vec3& wi) const override {
        return wi.z > 0 ? glm::vec3(kInvPi) : glm::vec3(0);
    }
    float pdf(const SurfaceHit&, const glm::vec3&, const glm::vec3& wi) const override {
        return wi.z > 0 ? wi.z * kInvPi : 0;
    }
    bool sample(const SurfaceHit&, const glm::vec3&, float, glm::vec2 u, BSDFSample* s) const override {
        s->wi = sample_cosine_hemisphere(u);
        s->pdf = s->wi.z * kInvPi;
        s->f = glm::vec3(kInvPi);
        s->weight = glm::vec3(1);
        s->specular = false;
        return s->pdf > 0;
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return glm::vec3(1); }
};

const ExitLambert kExitLambert;

bool is_black(const glm::vec3& v) { return !(v.x > 0 || v.y > 0 || v.z > 0); }
bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

std::vector<RecordedRay>* g_ray_log = nullptr;

namespace {

// camera_hit_known: the camera ray's hit is given (camera_hit, nullptr = escaped).
PathResult trace(const FrameScene& fs, const Ray& camera_ray, bool camera_hit_known, const SurfaceHit* camera_hit,
                 Sampler& sampler, int max_depth) {
    PathResult r;
    const RenderGeometry& geo = *fs.geometry;
    const bool has_lights = !fs.lights.empty();

    glm::vec3 beta(1.0f);
    Ray ray = camera_ray;
    bool specular = true;       // previous scattering was a delta lobe (or the camera)
    float prev_pdf = 0;         // solid-angle pdf of the previous BSDF sample
    glm::vec3 prev_p(0.0f);
    SurfaceHit hit;
    const Material* mat = nullptr;
    glm::vec3 wo(0.0f);
    bool at_exit = false;       // current vertex is a subsurface exit (already found)

    for (int depth = 0;; ++depth) {
        if (!at_exit) {
            ++r.rays;
            if (g_ray_log) g_ray_log->push_back({ray, false});
            const glm::vec3 dir = glm::normalize(ray.d);
            bool found;
            if (depth == 0 && camera_hit_known) {
                found = camera_hit != nullptr;
                if (found) hit = *camera_hit;
            } else {
                found = geo.intersect(ray, &hit);
            }
            if (!found) {
                for (size_t i = 0; i < fs.infinite_lights.size(); ++i) {
                    float light_pdf;
                    const glm::vec3 Le = fs.infinite_lights[i]->le_pdf(dir, &light_pdf);
                    if (is_black(Le)) continue;
                    const float w =
                        specular ? 1.0f : power_heuristic(prev_pdf, fs.infinite_light_pmf[i] * light_pdf);
                    r.L += beta * w * Le;
                }
                break;
            }
            wo = -dir;
            mat = fs.materials[hit.material].get();
            if (depth == 0) {
                r.hit = true;
                r.albedo = mat->albedo(hit);
                r.normal = hit.ns;
                r.depth = hit.t * glm::length(ray.d);
                r.object_id = hit.object_id;
            }
            const glm::vec3 Le = mat->emission();
            if (!is_black(Le) && glm::dot(wo, hit.ng) > 0) {
                float w = 1;
                const AreaLight* al = fs.object_area_light[hit.object];
                if (!specular && al)
                    w = power_heuristic(prev_pdf, fs.object_area_light_pmf[hit.object] * al->pdf_hit(prev_p, hit));
                r.L += beta * w * Le;
            }
        }
        at_exit = false;
        if (depth >= max_depth) break;

        const Frame frame(hit.ns);
        const glm::vec3 wo_l = frame.to_local(wo);
        const float wo_side = glm::dot(wo, hit.ng);

        // Next-event estimation.
        if (has_lights && !mat->is_specular(hit)) {
            const float ul = sampler.get1d();
            const glm::vec2 u2 = sampler.get2d();
            int chosen;
            fs.light_selection->sample(ul, nullptr, &chosen);
            const Light* light = fs.lights[chosen].get();
            const float p_select = fs.light_pmf[chosen];
            LightSample ls;
            if (p_select > 0 && light->sample(hit, u2, &ls) && ls.pdf > 0 && !is_black(ls.L)) {
                const glm::vec3 wi_l = frame.to_local(ls.wi);
                glm::vec3 f = mat->eval(hit, wo_l, wi_l) * std::abs(wi_l.z);
                // Shading and geometric normals must agree on the side of wi (no leaks).
                const bool reflect_geo = glm::dot(ls.wi, hit.ng) * wo_side > 0;
                const bool reflect_sh = wi_l.z * wo_l.z > 0;
                if (reflect_geo != reflect_sh) f = glm::vec3(0);
                if (!is_black(f)) {
                    Ray shadow = ls.infinite ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p);
                    ++r.rays;
                    if (g_ray_log) g_ray_log->push_back({shadow, true});
                    if (!geo.occluded(shadow)) {
                        const float w = ls.delta ? 1.0f : power_heuristic(p_select * ls.pdf, mat->pdf(hit, wo_l, wi_l));
                        r.L += beta * f * ls.L * (w / (p_select * ls.pdf));
                    }
                }
            }
        }

        // BSDF sampling.
        const float uc = sampler.get1d();
        const glm::vec2 u = sampler.get2d();
        BSDFSample bs;
        if (!mat->sample(hit, wo_l, uc, u, &bs)) break;
        const glm::vec3 wi = glm::normalize(frame.to_world(bs.wi));
        if ((glm::dot(wi, hit.ng) * wo_side > 0) != (bs.wi.z * wo_l.z > 0)) break;
        beta *= bs.weight;
        // A NaN/Inf weight poisons the sample: hand it to the film, which counts
        // it and keeps it out of the image (never hide it as black).
        if (!is_finite(beta)) { r.L = beta; break; }
        specular = bs.specular;
        prev_pdf = bs.pdf;
        prev_p = hit.p;
        if (is_black(beta)) break;

        // Entering an object with a random walk inside.
        if (const Subsurface* ss = mat->subsurface(); ss && glm::dot(wi, hit.ng) * wo_side < 0) {
            auto tracer = geo.object_tracer(hit);
            if (tracer) {
                SurfaceHit entry = hit;
                if (wo_side < 0) { entry.ng = -entry.ng; entry.ns = -entry.ns; }
                const SubsurfaceExit ex = ss->walk(entry, wi, sampler, *tracer);
                r.rays += uint64_t(ex.bounces) + 1;
                if (!ex.exited) break;
                beta *= ex.weight;
                if (!is_finite(beta)) { r.L = beta; break; }
                if (is_black(beta)) break;
                hit = ex.hit;
                mat = ex.exit_lobe ? ex.exit_lobe : &kExitLambert;
                wo = hit.ng;
                at_exit = true;
                specular = false;
                continue;
            }
        }

        if (depth >= 2) {
            const float q = std::max(0.0f, 1 - max_component(beta));
            if (sampler.get1d() < q) break;
            beta /= 1 - q;
        }
        ray = spawn_ray(hit, wi);
    }
    return r;
}

}  // namespace

PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth) {
    return trace(fs, camera_ray, false, nullptr, sampler, max_depth);
}

PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, const SurfaceHit* camera_hit, Sampler& sampler,
                      int max_depth) {
    return trace(fs, camera_ray, true, camera_hit, sampler, max_depth);
}

}  // namespace snowfx::render
