// "diffuse": Lambertian reflector; its colour is a linear Rec.709 albedo
// (every material also takes emission and emission_strength:
// material_registry.h).
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema materials --markdown` prints it
// as docs/parameters/materials.md#diffuse.
#include "render/materials/material_registry.h"
#include "render/materials/microfacet.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"
#include "render/perf/simd8.h"
#include "render/materials/texture.h"

#include <algorithm>

namespace snowfx::render {
namespace {

ParamTable params() {
    ParamSpec c = ParamRow::bounded_vec3("color", ParamType::Texture, glm::dvec3(0.8), 0, 1, "", "reflectance (albedo)");
    return {c};
}

// sample_cosine_hemisphere on wo's side and its density, written once over
// the float type F: float for one lane (sample()), simd::f8 for eight
// (sample_many()), so both give the same bits by construction.
template <class F>
void sample_cosine(F ux, F uy, F woz, F* wix, F* wiy, F* wiz, F* pdf) {
    simd::concentric_disk(ux, uy, wix, wiy);
    const F z = simd::sqrt(simd::max(simd::broadcast<F>(0.0f), simd::one_minus_squares(*wix, *wiy)));
    *wiz = simd::select(woz < 0.0f, -z, z);  // wo's side
    *pdf = z * kInvPi;
}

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
    // eval_pdf() lane by lane, without a virtual call per lane.
    void eval_pdf_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const glm::vec3* wi, glm::vec3* f,
                       float* pdf) const override {
        for (int k = 0; k < n; ++k) f[k] = Diffuse::eval_pdf(*hits[k], wo[k], wi[k], &pdf[k]);
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo, float, glm::vec2 u, BSDFSample* s) const override {
        sample_cosine(u.x, u.y, wo.z, &s->wi.x, &s->wi.y, &s->wi.z, &s->pdf);
        if (!(s->pdf > 0)) return false;
        finish(h, s);
        return true;
    }
    // The same kernel eight lanes at a time (an optional speed-up: sample()
    // alone is a complete material).
    void sample_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const float*, const glm::vec2* u,
                     BSDFSample* out, uint8_t* ok) const override {
        constexpr int kChunk = 64;
        float ux[kChunk], uy[kChunk], woz[kChunk];
        simd::for_chunks<kChunk>(n, [&](int base, int m, int m8) {
            for (int k = 0; k < m8; ++k) {
                const int i = base + std::min(k, m - 1);
                ux[k] = u[i].x; uy[k] = u[i].y; woz[k] = wo[i].z;
            }
            for (int k = 0; k < m8; k += 8) {
                simd::f8 wix, wiy, wiz, pdf;
                sample_cosine(simd::load(ux + k), simd::load(uy + k), simd::load(woz + k), &wix, &wiy, &wiz, &pdf);
                for (int l = 0; l < 8 && k + l < m; ++l) {
                    BSDFSample& s = out[base + k + l];
                    s.wi = {wix[l], wiy[l], wiz[l]};
                    s.pdf = pdf[l];
                    ok[base + k + l] = s.pdf > 0;
                    if (ok[base + k + l]) finish(*hits[base + k + l], &s);
                }
            }
        });
    }
    glm::vec3 albedo(const SurfaceHit& h) const override { return color_(h); }

private:
    // The sample's value and weight, f·cos/pdf = albedo.
    void finish(const SurfaceHit& h, BSDFSample* s) const {
        const glm::vec3 rho = color_(h);  // once: textures can be costly (noise)
        s->f = rho * kInvPi;
        s->weight = rho;
        s->specular = false;
    }

    TextureLookup color_;
};

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext& ctx) {
    return std::make_unique<Diffuse>(make_texture(p.get_texture("color"), ctx.textures));
}

MaterialRegistrar reg{"diffuse", params(), make};

}  // namespace
}  // namespace snowfx::render
