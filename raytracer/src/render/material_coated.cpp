// "coated_diffuse": a diffuse base under a clear dielectric coat (stone,
// varnished wood). Coat: smooth (delta) or GGX-rough specular reflection
// with exact Fresnel F. Base: light refracts in, scatters diffusely with
// internal re-reflections at the coat (Weidlich-Wilkie / Mitsuba "plastic"):
//   f_d = (1 - F(θi)) (1 - F(θo)) ρ / (π η² (1 - ρ F_dr,int))
// with F_dr,int the coat's internal diffuse Fresnel reflectance.
//   color      Texture  base albedo ρ, [0, 1]                         default 0.5
//   ior        Float    coat index of refraction                      default 1.5
//   roughness  Float    coat GGX alpha = roughness²; 0: smooth coat   default 0
#include "render/material_registry.h"
#include "render/microfacet.h"
#include "render/param_helpers.h"
#include "render/sampling.h"
#include "render/texture.h"

#include <cmath>

namespace snowfx::render {
namespace {

// Hemispherical average of Fresnel reflectance for light hitting the coat
// from inside (cosine-weighted).
float internal_diffuse_fresnel(float eta) {
    const int n = 2000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const float mu = (i + 0.5f) / n;
        sum += fresnel_dielectric(-mu, eta) * mu;
    }
    return float(2 * sum / n);
}

class CoatedDiffuse : public Material {
public:
    CoatedDiffuse(std::shared_ptr<const Texture> c, float eta, float alpha)
        : color_(std::move(c)), eta_(eta), ggx_(alpha), fdr_int_(internal_diffuse_fresnel(eta)) {}

    glm::vec3 eval(const SurfaceHit& h, const glm::vec3& wo0, const glm::vec3& wi0) const override {
        float unused;
        return eval_pdf(h, wo0, wi0, &unused);
    }
    glm::vec3 eval_pdf(const SurfaceHit& h, const glm::vec3& wo0, const glm::vec3& wi0, float* pdf_out) const override {
        *pdf_out = 0;
        if (!same_hemisphere(wo0, wi0)) return glm::vec3(0);
        const glm::vec3 wo = wo0.z < 0 ? -wo0 : wo0, wi = wo0.z < 0 ? -wi0 : wi0;
        const float Fo = fresnel_dielectric(wo.z, eta_);
        return eval_pdf_upper(h, wo, wi, Fo, p_specular(Fo), pdf_out);
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo0, const glm::vec3& wi0) const override {
        if (!same_hemisphere(wo0, wi0)) return 0;
        const glm::vec3 wo = wo0.z < 0 ? -wo0 : wo0, wi = wo0.z < 0 ? -wi0 : wi0;
        return pdf_upper(wo, wi, p_specular(fresnel_dielectric(wo.z, eta_)));
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo0, float uc, glm::vec2 u, BSDFSample* s) const override {
        if (wo0.z == 0) return false;
        const float flip = wo0.z < 0 ? -1.0f : 1.0f;
        const glm::vec3 wo = wo0 * flip;
        const float Fo = fresnel_dielectric(wo.z, eta_);  // computed once for the lobe choice, pdf and eval
        const float ps = p_specular(Fo);
        glm::vec3 wi;
        if (uc < ps) {
            if (ggx_.effectively_smooth()) {
                wi = reflect_z(wo);
                s->wi = wi * flip;
                s->pdf = ps;
                s->f = glm::vec3(Fo / wi.z);
                s->weight = glm::vec3(Fo / ps);
                s->specular = true;
                return true;
            }
            const glm::vec3 wm = ggx_.sample_wm(wo, u);
            wi = glm::reflect(-wo, wm);
        } else {
            wi = sample_cosine_hemisphere(u);
        }
        if (wi.z <= 0) return false;
        s->wi = wi * flip;
        s->f = eval_pdf_upper(h, wo, wi, Fo, ps, &s->pdf);  // = eval, pdf(h, wo, wi): wo, wi both above
        if (s->pdf <= 0) return false;
        s->weight = s->f * wi.z / s->pdf;
        s->specular = false;
        return true;
    }
    glm::vec3 albedo(const SurfaceHit& h) const override { return color_(h); }

private:
    // Probability of choosing the coat lobe: its Fresnel reflectance, kept
    // within [0.05, 0.95] so neither lobe starves.
    // Fo: the coat's Fresnel reflectance F(θo).
    static float p_specular(float Fo) { return std::clamp(Fo, 0.05f, 0.95f); }
    // eval and pdf with wo, wi both in the upper hemisphere. Value and density
    // at once: the half vector, D and Λ(wo) are shared by the coat's value
    // and density (Λ: G = 1 / (1 + Λo + Λi), G1 = 1 / (1 + Λo); the density
    // D_visible / (4 wo·wm) = G1 D / (4 cos θo), as spec_pdf).
    glm::vec3 eval_pdf_upper(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi, float Fo, float ps,
                             float* pdf) const {
        float p = (1 - ps) * wi.z * kInvPi;
        glm::vec3 f = diffuse(h, wi, Fo);
        glm::vec3 wm = wo + wi;
        if (!ggx_.effectively_smooth() && glm::dot(wm, wm) > 0) {
            wm = glm::normalize(wm);
            const float D = ggx_.D(wm), lo = ggx_.lambda(wo);
            p += ps * (D / (4 * wo.z * (1 + lo)));
            f += glm::vec3(D * fresnel_dielectric(glm::dot(wo, wm), eta_) /
                           (4 * wo.z * wi.z * (1 + lo + ggx_.lambda(wi))));
        }
        *pdf = p;
        return f;
    }
    float pdf_upper(const glm::vec3& wo, const glm::vec3& wi, float ps) const {
        float p = (1 - ps) * wi.z * kInvPi;
        if (!ggx_.effectively_smooth()) p += ps * spec_pdf(wo, wi);
        return p;
    }
    glm::vec3 diffuse(const SurfaceHit& h, const glm::vec3& wi, float Fo) const {
        const glm::vec3 rho = color_(h);
        const float t = (1 - fresnel_dielectric(wi.z, eta_)) * (1 - Fo);
        return rho * t / (kPi * eta_ * eta_ * (glm::vec3(1) - rho * fdr_int_));
    }
    float spec_pdf(const glm::vec3& wo, const glm::vec3& wi) const {
        glm::vec3 wm = wo + wi;
        if (glm::dot(wm, wm) == 0) return 0;
        wm = glm::normalize(wm);
        return ggx_.D(wm) / (4 * wo.z * (1 + ggx_.lambda(wo)));
    }
    TextureLookup color_;
    float eta_;
    GGX ggx_;
    float fdr_int_;
};

ParamTable params() {
    return {param_vec("color", ParamType::Texture, glm::dvec3(0.5), 0, 1, "", "base albedo"),
            param_float("ior", 1.5, 1.0, 3.0, "", "coat index of refraction"),
            param_float("roughness", 0.0, 0, 1, "", "coat GGX alpha = roughness²; 0 = smooth")};
}

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext& ctx) {
    const float r = float(p.get_float("roughness"));
    return std::make_unique<CoatedDiffuse>(make_texture(p.get_texture("color"), ctx.textures),
                                           float(p.get_float("ior")), r * r);
}

MaterialRegistrar reg{"coated_diffuse", params(), make};

}  // namespace
}  // namespace snowfx::render
