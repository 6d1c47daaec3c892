// The reference path integrator (reference_path.h): pbrt-v4's
// PathIntegrator::Li over snowfx's scene interfaces. Every choice that
// defines the estimator is the wavefront's (integrator.h): lights picked in
// proportion to power (FrameScene::light_pmf) with MIS by the power heuristic
// on every non-delta light, the BSDF's own sampling, a path of at most
// max_depth scattering events, the subsurface protocol of subsurface.h. How
// the random numbers are drawn and when roulette plays may differ: both
// estimators stay unbiased.
#include "render/integrator/reference_path.h"

#include "render/camera/camera.h"
#include "render/integrator/exit_lobe.h"
#include "render/sampling/filter.h"
#include "render/sampling/sampling.h"

#include <cmath>
#include <stdexcept>

namespace snowfx::render {
namespace {

bool is_black(const glm::vec3& v) { return !(v.x > 0 || v.y > 0 || v.z > 0); }
bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The geometric and the shading normal agree on whether wi is on wo's side
// (reflection) or not (transmission); if not, the path would leak.
bool sides_agree(const SurfaceHit& hit, const glm::vec3& wo, const glm::vec3& wi, const Frame& frame) {
    const bool geometric = glm::dot(wi, hit.ng) * glm::dot(wo, hit.ng) > 0;
    const bool shading = frame.to_local(wi).z * frame.to_local(wo).z > 0;
    return geometric == shading;
}

// Next-event estimation (pbrt-v4's SampleLd): one light chosen in proportion
// to its power, one point on it, weighed against BSDF sampling.
glm::vec3 sample_ld(const FrameScene& fs, const SurfaceHit& hit, const Material& mat, const Frame& frame,
                    const glm::vec3& wo, Sampler& sampler) {
    const float u_light = sampler.get1d();
    const glm::vec2 u = sampler.get2d();
    const int l = fs.light_selection->sample_bin(u_light);
    const float p_select = fs.light_pmf[size_t(l)];
    LightSample ls;
    if (!(p_select > 0) || !fs.lights[size_t(l)]->sample(hit, u, &ls) || !(ls.pdf > 0) || is_black(ls.L))
        return glm::vec3(0);
    const glm::vec3 wi_l = frame.to_local(ls.wi);
    float bsdf_pdf;
    const glm::vec3 f = mat.eval_pdf(hit, frame.to_local(wo), wi_l, &bsdf_pdf) * std::abs(wi_l.z);
    if (is_black(f) || !sides_agree(hit, wo, ls.wi, frame)) return glm::vec3(0);
    const Ray shadow = ls.infinite ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p);
    if (fs.geometry->occluded(shadow)) return glm::vec3(0);
    const float light_pdf = p_select * ls.pdf;
    const float w = ls.delta ? 1.0f : power_heuristic(light_pdf, bsdf_pdf);
    return f * ls.L * (w / light_pdf);
}

}  // namespace

glm::vec3 reference_li(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth) {
    glm::vec3 L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    bool specular_bounce = true;  // the camera ray: nothing to weigh emission against
    float p_b = 0;                // solid-angle pdf of the last BSDF sample ...
    glm::vec3 p_prev(0.0f);       // ... and the point it left from
    SurfaceHit hit;
    const Material* mat = nullptr;
    glm::vec3 wo(0.0f);
    bool at_exit = false;  // `hit` is where a subsurface walk left its object
    for (int depth = 0;; ++depth) {
        if (!at_exit) {
            if (!fs.geometry->intersect(ray, &hit)) {
                // Escaped: the infinite lights, weighed against sampling them.
                for (size_t i = 0; i < fs.infinite_lights.size(); ++i) {
                    float light_pdf;
                    const glm::vec3 Le = fs.infinite_lights[i]->le_pdf(ray.d, &light_pdf);
                    const float w =
                        specular_bounce ? 1.0f : power_heuristic(p_b, fs.infinite_light_pmf[i] * light_pdf);
                    L += beta * w * Le;
                }
                break;
            }
            mat = fs.materials[size_t(hit.material)].get();
            wo = -ray.d;
            // Emission found by BSDF sampling, weighed against sampling its area light.
            const glm::vec3 Le = mat->emission();
            if (!is_black(Le) && glm::dot(wo, hit.ng) > 0) {
                const AreaLight* al = hit.object >= 0 ? fs.object_area_light[size_t(hit.object)] : nullptr;
                float w = 1;
                if (!specular_bounce && al)
                    w = power_heuristic(p_b, fs.object_area_light_pmf[size_t(hit.object)] * al->pdf_hit(p_prev, hit));
                L += beta * w * Le;
            }
        }
        at_exit = false;
        if (depth == max_depth) break;

        const Frame frame(hit.ns);
        if (!fs.lights.empty() && !mat->is_specular(hit)) L += beta * sample_ld(fs, hit, *mat, frame, wo, sampler);

        // BSDF sampling: the next direction.
        const float uc = sampler.get1d();
        const glm::vec2 u = sampler.get2d();
        BSDFSample bs;
        if (!mat->sample(hit, frame.to_local(wo), uc, u, &bs)) break;
        const glm::vec3 wi = glm::normalize(frame.to_world(bs.wi));
        if (!sides_agree(hit, wo, wi, frame)) break;
        beta *= bs.weight;
        if (!is_finite(beta)) return beta;  // a poisoned sample: the film counts it
        if (is_black(beta)) break;
        specular_bounce = bs.specular;
        p_b = bs.pdf;
        p_prev = hit.p;

        // Into an object with a walk: the material walks, the path goes on from its exit.
        const float wo_side = glm::dot(wo, hit.ng);
        const Subsurface* ss = mat->subsurface();
        if (ss && glm::dot(wi, hit.ng) * wo_side < 0) {
            if (const auto tracer = fs.geometry->object_tracer(hit)) {
                SurfaceHit entry = hit;  // normals outward: towards where the path came from
                if (wo_side < 0) {
                    entry.ng = -entry.ng;
                    entry.ns = -entry.ns;
                }
                const SubsurfaceExit ex = ss->walk(entry, wi, sampler, *tracer);
                if (!ex.exited) break;
                beta *= ex.weight;
                if (!is_finite(beta)) return beta;
                if (is_black(beta)) break;
                hit = ex.hit;
                hit.footprint = 0;
                mat = ex.exit_lobe ? ex.exit_lobe : &kLambertianExit;
                wo = hit.ng;
                specular_bounce = false;
                at_exit = true;
                continue;
            }
        }
        ray = spawn_ray(hit, wi);

        // Russian roulette from the third vertex on.
        if (depth >= 2 && max_component(beta) < 1) {
            const float q = 1 - max_component(beta);
            if (sampler.get1d() < q) break;
            beta /= 1 - q;
        }
    }
    return L;
}

Film render_reference(const FrameJob& job) {
    if (!job.scene || !job.geometry) throw std::runtime_error("render_reference: no scene or geometry");
    const RenderSettings& rs = job.scene->render;
    const int W = rs.width, H = rs.height;
    if (W <= 0 || H <= 0) throw std::runtime_error("render_reference: image size must be positive");
    if (job.spp <= 0) throw std::runtime_error("render_reference: spp must be positive");
    // The particle level of detail render_frame gives the same camera.
    ParticleView view;
    view.eye = glm::vec3(job.camera.position);
    const bool perspective = job.camera.type == "pinhole" || job.camera.type == "thin_lens";
    view.pixel_angle = perspective ? 2 * std::tan(float(job.camera.fov) * 0.5f) / float(H) : 0.0f;
    const std::unique_ptr<FrameScene> fs = build_frame_scene(*job.scene, *job.geometry, &view);
    if (!fs->hazes.empty()) throw std::runtime_error("render_reference: distant snowfall (hazes) is not supported");
    const Camera camera(job.camera, W, H);
    const Filter filter(rs.filter, float(rs.filter_radius));

    Film film;
    film.width = W;
    film.height = H;
    const size_t n_pixels = size_t(W) * size_t(H);
    film.layers["beauty"] = {{"R", "G", "B"}, std::vector<float>(3 * n_pixels, 0.0f)};
    film.layers["variance"] = {{"R", "G", "B"}, std::vector<float>(3 * n_pixels, 0.0f)};
    film.layers["spp"] = {{"count"}, std::vector<float>(n_pixels, 0.0f)};
    std::vector<float>& beauty = film.layers["beauty"].data;
    std::vector<float>& variance = film.layers["variance"].data;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            Sampler sampler(uint32_t(x), uint32_t(y), 0, job.seed);
            glm::dvec3 mean(0.0), m2(0.0);  // Welford over the finite samples
            int n = 0;
            for (int s = 0; s < job.spp; ++s) {
                sampler.start_sample(uint32_t(s));
                // The camera dimensions as render_frame draws them: film, lens, time.
                const glm::vec2 film_p = glm::vec2(float(x) + 0.5f, float(y) + 0.5f) + filter.sample(sampler.get2d());
                glm::vec2 lens(0.5f);
                if (camera.has_lens()) lens = sampler.get2d();
                else sampler.skip(2);
                const float time = camera.has_motion() ? sampler.get_third(0) : 0.0f;
                sampler.skip(1);
                const glm::vec3 Li = reference_li(*fs, camera.generate(film_p, lens, time), sampler, rs.max_depth);
                if (std::isnan(Li.x) || std::isnan(Li.y) || std::isnan(Li.z)) { ++film.nan_samples; continue; }
                if (!is_finite(Li)) { ++film.inf_samples; continue; }
                ++n;
                const glm::dvec3 d = glm::dvec3(Li) - mean;
                mean += d / double(n);
                m2 += d * (glm::dvec3(Li) - mean);
            }
            const size_t p = size_t(y) * size_t(W) + size_t(x);
            for (int c = 0; c < 3; ++c) {
                beauty[3 * p + size_t(c)] = float(mean[c]);
                variance[3 * p + size_t(c)] = n > 1 ? float(m2[c] / (n - 1) / n) : 0.0f;
            }
            film.layers["spp"].data[p] = float(n);
        }
    return film;
}

}  // namespace snowfx::render
