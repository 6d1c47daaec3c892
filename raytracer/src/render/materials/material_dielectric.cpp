// "dielectric": glass/ice interface, smooth or rough (GGX), exact Fresnel.
// The mesh's winding normal points to the outside (index 1).
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema materials --markdown` prints it
// as docs/parameters/materials.md#dielectric.
#include "render/materials/dielectric_bsdf.h"
#include "render/materials/material_registry.h"
#include "scene/param_table.h"

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::real("ior", 1.5, 1.0, 4.0, "", "index of refraction of the inside (ice: 1.31)"),
            ParamRow::real("roughness", 0.0, 0, 1, "", "GGX alpha = roughness²; 0 = smooth"),
            ParamRow::bounded_vec3("tint", ParamType::Color, glm::dvec3(1), 0, 1, "", "multiplier on transmitted light")};
}

class Dielectric : public Material {
public:
    Dielectric(float eta, float alpha, glm::vec3 tint) : bsdf_(eta, alpha), tint_(tint) {}
    glm::vec3 eval(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override {
        return apply_tint(bsdf_.eval(wo, wi), wo, wi);
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override { return bsdf_.pdf(wo, wi); }
    bool sample(const SurfaceHit&, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const override {
        if (!bsdf_.sample(wo, uc, u, s)) return false;
        s->f = apply_tint(s->f, wo, s->wi);
        s->weight = apply_tint(s->weight, wo, s->wi);
        return true;
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return tint_; }
    bool is_specular(const SurfaceHit&) const override { return bsdf_.is_smooth(); }

private:
    glm::vec3 apply_tint(const glm::vec3& v, const glm::vec3& wo, const glm::vec3& wi) const {
        return wo.z * wi.z < 0 ? v * tint_ : v;
    }
    DielectricBSDF bsdf_;
    glm::vec3 tint_;
};

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext&) {
    const float r = float(p.get_float("roughness"));
    return std::make_unique<Dielectric>(float(p.get_float("ior")), r * r, glm::vec3(p.get_vec3("tint")));
}

MaterialRegistrar reg{"dielectric", params(), make};

}  // namespace
}  // namespace snowfx::render
