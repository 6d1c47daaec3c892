// "diffuse": Lambertian reflector.
//   color  Texture  reflectance (albedo), linear Rec.709, [0, 1]   default 0.8
//   (+ emission, emission_strength: see material_registry.h)
#include "render/material_registry.h"
#include "render/microfacet.h"
#include "render/param_helpers.h"
#include "render/sampling.h"
#include "render/texture.h"

namespace snowfx::render {
namespace {

class Diffuse : public Material {
public:
    explicit Diffuse(std::shared_ptr<const Texture> c) : color_(std::move(c)) {}
    glm::vec3 eval(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const override {
        if (!same_hemisphere(wo, wi)) return glm::vec3(0);
        return color_(h) * kInvPi;
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override {
        return same_hemisphere(wo, wi) ? abs_cos_theta(wi) * kInvPi : 0;
    }
    glm::vec3 eval_pdf(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi, float* pdf_out) const override {
        const bool same = same_hemisphere(wo, wi);
        *pdf_out = same ? abs_cos_theta(wi) * kInvPi : 0;
        return same ? color_(h) * kInvPi : glm::vec3(0);
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo, float, glm::vec2 u, BSDFSample* s) const override {
        glm::vec3 wi = sample_cosine_hemisphere(u);
        if (wo.z < 0) wi.z = -wi.z;
        s->wi = wi;
        s->pdf = abs_cos_theta(wi) * kInvPi;
        if (s->pdf <= 0) return false;
        const glm::vec3 rho = color_(h);  // once: textures can be costly (noise)
        s->f = rho * kInvPi;
        s->weight = rho;
        s->specular = false;
        return true;
    }
    glm::vec3 albedo(const SurfaceHit& h) const override { return color_(h); }

private:
    TextureLookup color_;
};

ParamTable params() {
    ParamSpec c = param_vec("color", ParamType::Texture, glm::dvec3(0.8), 0, 1, "", "reflectance (albedo)");
    return {c};
}

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext& ctx) {
    return std::make_unique<Diffuse>(make_texture(p.get_texture("color"), ctx.textures));
}

MaterialRegistrar reg{"diffuse", params(), make};

}  // namespace
}  // namespace snowfx::render
