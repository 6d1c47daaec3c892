// "conductor": GGX microfacet metal with the exact conductor Fresnel term
// (complex index eta + i·k per channel; defaults: gold). A roughness below
// ~0.03 is a perfect mirror.
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema materials --markdown` prints it
// as docs/parameters/materials.md#conductor.
#include "render/materials/material_registry.h"
#include "render/materials/microfacet.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::bounded_vec3("eta", ParamType::Color, {0.143, 0.375, 1.442}, 0.01, 100, "", "real part of the complex IOR"),
            ParamRow::bounded_vec3("k", ParamType::Color, {3.983, 2.386, 1.603}, 0, 100, "", "extinction coefficient"),
            ParamRow::real("roughness", 0.2, 0, 1, "", "GGX alpha = roughness²")};
}

class Conductor : public Material {
public:
    Conductor(glm::vec3 eta, glm::vec3 k, float alpha) : eta_(eta), k_(k), ggx_(alpha) {}

    glm::vec3 eval(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override {
        if (!same_hemisphere(wo, wi) || ggx_.effectively_smooth()) return glm::vec3(0);
        const float co = abs_cos_theta(wo), ci = abs_cos_theta(wi);
        if (co == 0 || ci == 0) return glm::vec3(0);
        glm::vec3 wm = wi + wo;
        if (glm::dot(wm, wm) == 0) return glm::vec3(0);
        wm = glm::normalize(wm);
        const glm::vec3 F = fresnel_conductor(std::abs(glm::dot(wo, wm)), eta_, k_);
        return ggx_.D(wm) * F * ggx_.G(wo, wi) / (4 * ci * co);
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override {
        if (!same_hemisphere(wo, wi) || ggx_.effectively_smooth()) return 0;
        glm::vec3 wm = wo + wi;
        if (glm::dot(wm, wm) == 0) return 0;
        wm = glm::normalize(wm);
        if (wm.z < 0) wm = -wm;
        return ggx_.pdf(wo, wm) / (4 * std::abs(glm::dot(wo, wm)));
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo, float, glm::vec2 u, BSDFSample* s) const override {
        if (ggx_.effectively_smooth()) {
            s->wi = reflect_z(wo);
            s->f = fresnel_conductor(abs_cos_theta(wo), eta_, k_) / abs_cos_theta(s->wi);
            s->weight = fresnel_conductor(abs_cos_theta(wo), eta_, k_);
            s->pdf = 1;
            s->specular = true;
            return true;
        }
        if (wo.z == 0) return false;
        const glm::vec3 wo_up = wo.z < 0 ? -wo : wo;
        glm::vec3 wm = ggx_.sample_wm(wo_up, u);
        if (wo.z < 0) wm = -wm;
        const glm::vec3 wi = glm::reflect(-wo, wm);
        if (!same_hemisphere(wo, wi)) return false;
        s->wi = wi;
        s->pdf = pdf(h, wo, wi);
        if (s->pdf <= 0) return false;
        s->f = eval(h, wo, wi);
        s->weight = s->f * abs_cos_theta(wi) / s->pdf;
        s->specular = false;
        return true;
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return fresnel_conductor(1.0f, eta_, k_); }
    bool is_specular(const SurfaceHit&) const override { return ggx_.effectively_smooth(); }

private:
    glm::vec3 eta_, k_;
    GGX ggx_;
};

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext&) {
    const float r = float(p.get_float("roughness"));
    return std::make_unique<Conductor>(glm::vec3(p.get_vec3("eta")), glm::vec3(p.get_vec3("k")), r * r);
}

MaterialRegistrar reg{"conductor", params(), make};

}  // namespace
}  // namespace snowfx::render
