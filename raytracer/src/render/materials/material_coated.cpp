// "coated_diffuse": a diffuse base under a clear dielectric coat (stone,
// varnished wood). Coat: smooth (delta) or GGX-rough specular reflection
// with exact Fresnel F. Base: light refracts in, scatters diffusely with
// internal re-reflections at the coat (Weidlich-Wilkie / Mitsuba "plastic"):
//   f_d = (1 - F(θi)) (1 - F(θo)) ρ / (π η² (1 - ρ F_dr,int))
// with F_dr,int the coat's internal diffuse Fresnel reflectance, ρ the base's
// colour and η the coat's ior.
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema materials --markdown` prints it
// as docs/parameters/materials.md#coated_diffuse.
#include "render/materials/material_registry.h"
#include "render/materials/microfacet.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"
#include "render/perf/simd8.h"
#include "render/materials/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace snowfx::render {
namespace {

ParamTable params() {
    return {ParamRow::bounded_vec3("color", ParamType::Texture, glm::dvec3(0.5), 0, 1, "", "base albedo"),
            ParamRow::real("ior", 1.5, 1.0, 3.0, "", "coat index of refraction"),
            ParamRow::real("roughness", 0.0, 0, 1, "", "coat GGX alpha = roughness²; 0 = smooth")};
}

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

// A rough coat's sample() for one lane (F = float) or eight (F = simd::f8).
template <class F>
struct CoatSample {
    // In: wo (local), the lobe choice uc, the direction's u; per channel the
    // base albedo ρ and the diffuse denominator π η² (1 - ρ F_dr,int).
    F wox, woy, woz, uc, ux, uy, rho[3], den[3];
    // Out: wi (local), f, the weight f·cos θi / pdf, pdf, and whether a direction was produced.
    F wix, wiy, wiz, f[3], w[3], pdf;
    simd::mask_t<F> ok;
};

// The kernel below spells every product that feeds a sum with simd::fmadd
// (one rounding, in both instantiations), so the compiler has no
// contraction of its own to choose (docs/renderer.md, "Writing a kernel
// once"). Products by ±1 (flip) and by powers of two are exact and need not.
// Its Fresnel, D and Λ are microfacet.h's, the same kernels eval() and pdf()
// run for one lane.

// The lobe chosen by uc against p_specular(F(θo)), the coat's visible
// normal (GGX::sample_wm) or the base's cosine direction from one
// concentric-disk point, then the value and density of both lobes
// (as rough_eval). Both lobes are computed and one selected: the lobe
// choice is random per lane. Written once over F: sample() runs it with
// float, sample_many() with simd::f8, so both agree by construction.
template <class F>
void rough_sample(CoatSample<F>& S, const GGX& ggx, float eta) {
    using simd::broadcast;
    using simd::dot3;
    using simd::fmadd;
    const float alpha = ggx.alpha(), alpha2 = alpha * alpha;
    const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f), a2 = broadcast<F>(alpha2);
    const F woz = S.woz;
    // wo flipped to the upper hemisphere (wi flips back at the end).
    const F flip = simd::select(woz < 0.0f, broadcast<F>(-1.0f), one);
    const F ox = S.wox * flip, oy = S.woy * flip, oz = woz * flip;
    const F Fo = fresnel_dielectric(oz, eta);
    const F ps = simd::min(simd::max(Fo, broadcast<F>(0.05f)), broadcast<F>(0.95f));  // p_specular

    // The concentric-disk point of u, for both lobes.
    F px, py;
    simd::concentric_disk(S.ux, S.uy, &px, &py);

    // Coat: the visible normal of the stretched configuration (Heitz 2018), wo reflected about it.
    const F hl = 1.0f / simd::sqrt(fmadd(a2, fmadd(oy, oy, ox * ox), oz * oz));
    const F hx = alpha * ox * hl, hy = alpha * oy * hl, hz = oz * hl;
    const auto pole = !(hz < 0.99999f);
    const F tl = 1.0f / simd::sqrt(fmadd(hx, hx, hy * hy));
    const F t1x = simd::select(pole, one, -hy * tl), t1y = simd::select(pole, zero, hx * tl);
    const F t2x = -hz * t1y, t2y = hz * t1x, t2z = fmadd(hx, t1y, -(hy * t1x));
    const F hh = simd::sqrt(simd::max(zero, fmadd(-px, px, one)));
    const F s = (1.0f + hz) / 2.0f;
    const F qy = fmadd(1.0f - s, hh, s * py);
    const F qz = simd::sqrt(simd::max(zero, simd::one_minus_squares(px, qy)));
    const F nx = alpha * dot3(px, qy, qz, t1x, t2x, hx), ny = alpha * dot3(px, qy, qz, t1y, t2y, hy);
    const F nz = simd::max(broadcast<F>(1e-6f), fmadd(qy, t2z, qz * hz));
    const F nl = 1.0f / simd::sqrt(dot3(nx, ny, nz, nx, ny, nz));
    const F mx = nx * nl, my = ny * nl, mz = nz * nl;
    const F om2 = 2.0f * dot3(ox, oy, oz, mx, my, mz);
    // Base: the cosine-weighted direction.
    const F dz = simd::sqrt(simd::max(zero, simd::one_minus_squares(px, py)));
    const auto coat = S.uc < ps;
    const F ix = simd::select(coat, fmadd(om2, mx, -ox), px), iy = simd::select(coat, fmadd(om2, my, -oy), py);
    const F iz = simd::select(coat, fmadd(om2, mz, -oz), dz);

    // Value and density of both lobes (as rough_eval).
    const F tr = (1.0f - fresnel_dielectric(iz, eta)) * (1.0f - Fo);
    const F hx2 = ox + ix, hy2 = oy + iy, hz2 = oz + iz;
    const F h2 = dot3(hx2, hy2, hz2, hx2, hy2, hz2);
    const F il = 1.0f / simd::sqrt(h2);
    const F wx = hx2 * il, wy = hy2 * il, wz = hz2 * il;
    const F D = ggx.D(wz);
    const F lo = ggx.lambda(oz), li = ggx.lambda(iz);
    const auto half = h2 > 0.0f;
    const F p_coat = simd::select(half, ps * (D / (4.0f * oz * (1.0f + lo))), zero);
    const F p = fmadd((1.0f - ps) * iz, broadcast<F>(kInvPi), p_coat);
    const F fs = simd::select(
        half, D * fresnel_dielectric(dot3(ox, oy, oz, wx, wy, wz), eta) / (4.0f * oz * iz * (1.0f + lo + li)), zero);
    S.ok = (woz != 0.0f) & (iz > 0.0f) & (p > 0.0f);
    S.wix = ix * flip;
    S.wiy = iy * flip;
    S.wiz = iz * flip;
    for (int c = 0; c < 3; ++c) {
        S.f[c] = S.rho[c] * tr / S.den[c] + fs;
        S.w[c] = S.f[c] * iz / p;
    }
    S.pdf = p;
}

// A rough coat's eval_pdf(): eval_pdf() runs it for one lane (F = float),
// eval_pdf_many() for eight (simd::f8), so both agree by construction
// (BsdfSampling.EvalPdfManyIsEvalPdfLaneByLane checks it). In wo, wi (local)
// and per channel ρ and the base's denominator; out f and the density (0
// when wo and wi are on opposite sides). Its operations are those of the
// scalar code it replaced, products that feed a sum spelled as GCC had
// contracted them there, so images did not change.
template <class F>
struct CoatEval {
    F wox, woy, woz, wix, wiy, wiz, rho[3], den[3];
    F f[3], pdf;
};

template <class F>
void rough_eval(CoatEval<F>& E, const GGX& ggx, float eta) {
    using simd::broadcast;
    using simd::fmadd;
    const F zero = broadcast<F>(0.0f), one = broadcast<F>(1.0f);
    const auto same = E.woz * E.wiz > 0.0f;  // same_hemisphere
    const F flip = simd::select(E.woz < 0.0f, broadcast<F>(-1.0f), one);
    const F ox = E.wox * flip, oy = E.woy * flip, oz = E.woz * flip;
    const F ix = E.wix * flip, iy = E.wiy * flip, iz = E.wiz * flip;
    const F Fo = fresnel_dielectric(oz, eta);
    const F ps = simd::min(simd::max(Fo, broadcast<F>(0.05f)), broadcast<F>(0.95f));  // p_specular
    const F p_base = (1.0f - ps) * iz * kInvPi;
    const F tr = (1.0f - fresnel_dielectric(iz, eta)) * (1.0f - Fo);
    const F mx0 = ox + ix, my0 = oy + iy, mz0 = oz + iz;
    const F h2 = fmadd(mz0, mz0, fmadd(my0, my0, mx0 * mx0));
    const auto half = h2 > 0.0f;
    const F il = 1.0f / simd::sqrt(h2);
    const F mx = mx0 * il, my = my0 * il, mz = mz0 * il;
    const F D = ggx.D(mz), lo = ggx.lambda(oz);
    const F p = simd::select(half, fmadd(ps, D / (4.0f * oz * (1.0f + lo)), p_base), p_base);
    const F fs = D * fresnel_dielectric(fmadd(oz, mz, fmadd(oy, my, ox * mx)), eta) /
                 (4.0f * oz * iz * (1.0f + lo + ggx.lambda(iz)));
    for (int c = 0; c < 3; ++c) {
        const F fd = E.rho[c] * tr / E.den[c];
        E.f[c] = simd::select(same, simd::select(half, fd + fs, fd), zero);
    }
    E.pdf = simd::select(same, p, zero);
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
        if (!ggx_.effectively_smooth()) {  // a rough coat: one lane of eval_pdf_many's kernel
            CoatEval<float> e;
            e.wox = wo0.x; e.woy = wo0.y; e.woz = wo0.z;
            e.wix = wi0.x; e.wiy = wi0.y; e.wiz = wi0.z;
            const glm::vec3 rho = color_(h);
            for (int ch = 0; ch < 3; ++ch) { e.rho[ch] = rho[ch]; e.den[ch] = base_den(rho[ch]); }
            rough_eval(e, ggx_, eta_);
            *pdf_out = e.pdf;
            return {e.f[0], e.f[1], e.f[2]};
        }
        *pdf_out = 0;
        if (!same_hemisphere(wo0, wi0)) return glm::vec3(0);
        const glm::vec3 wo = wo0.z < 0 ? -wo0 : wo0, wi = wo0.z < 0 ? -wi0 : wi0;
        const float Fo = fresnel_dielectric(wo.z, eta_);
        return smooth_eval_pdf_upper(h, wi, Fo, p_specular(Fo), pdf_out);
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo0, const glm::vec3& wi0) const override {
        if (!same_hemisphere(wo0, wi0)) return 0;
        const glm::vec3 wo = wo0.z < 0 ? -wo0 : wo0, wi = wo0.z < 0 ? -wi0 : wi0;
        return pdf_upper(wo, wi, p_specular(fresnel_dielectric(wo.z, eta_)));
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo0, float uc, glm::vec2 u, BSDFSample* s) const override {
        if (!ggx_.effectively_smooth()) {  // a rough coat
            CoatSample<float> c;
            c.wox = wo0.x; c.woy = wo0.y; c.woz = wo0.z;
            c.uc = uc; c.ux = u.x; c.uy = u.y;
            const glm::vec3 rho = color_(h);
            for (int ch = 0; ch < 3; ++ch) { c.rho[ch] = rho[ch]; c.den[ch] = base_den(rho[ch]); }
            rough_sample(c, ggx_, eta_);
            s->wi = {c.wix, c.wiy, c.wiz};
            s->f = {c.f[0], c.f[1], c.f[2]};
            s->weight = {c.w[0], c.w[1], c.w[2]};
            s->pdf = c.pdf;
            s->specular = false;
            return c.ok;
        }
        if (wo0.z == 0) return false;
        const float flip = wo0.z < 0 ? -1.0f : 1.0f;
        const glm::vec3 wo = wo0 * flip;
        const float Fo = fresnel_dielectric(wo.z, eta_);  // computed once for the lobe choice, pdf and eval
        const float ps = p_specular(Fo);
        glm::vec3 wi;
        if (uc < ps) {  // the smooth coat's mirror reflection
            wi = reflect_z(wo);
            s->wi = wi * flip;
            s->pdf = ps;
            s->f = glm::vec3(Fo / wi.z);
            s->weight = glm::vec3(Fo / ps);
            s->specular = true;
            return true;
        }
        wi = sample_cosine_hemisphere(u);
        if (wi.z <= 0) return false;
        s->wi = wi * flip;
        s->f = smooth_eval_pdf_upper(h, wi, Fo, ps, &s->pdf);  // = eval, pdf(h, wo, wi): wo, wi both above
        if (s->pdf <= 0) return false;
        s->weight = s->f * wi.z / s->pdf;
        s->specular = false;
        return true;
    }
    void sample_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const float* uc, const glm::vec2* u,
                     BSDFSample* out, uint8_t* ok) const override {
        if (ggx_.effectively_smooth()) { Material::sample_many(n, hits, wo, uc, u, out, ok); return; }
        // The rough coat's kernel eight lanes at a time; the last group's
        // padding repeats its last lane.
        simd::for_chunks<8>(n, [&](int base, int m, int) {
            CoatSample<simd::f8> c;
            for (int l = 0; l < 8; ++l) {
                const int i = base + std::min(l, m - 1);
                c.wox[l] = wo[i].x; c.woy[l] = wo[i].y; c.woz[l] = wo[i].z;
                c.uc[l] = uc[i]; c.ux[l] = u[i].x; c.uy[l] = u[i].y;
                const glm::vec3 rho = color_(*hits[i]);
                for (int ch = 0; ch < 3; ++ch) { c.rho[ch][l] = rho[ch]; c.den[ch][l] = base_den(rho[ch]); }
            }
            rough_sample(c, ggx_, eta_);
            for (int l = 0; l < m; ++l) {
                BSDFSample& s = out[base + l];
                s.wi = {c.wix[l], c.wiy[l], c.wiz[l]};
                s.f = {c.f[0][l], c.f[1][l], c.f[2][l]};
                s.weight = {c.w[0][l], c.w[1][l], c.w[2][l]};
                s.pdf = c.pdf[l];
                s.specular = false;
                ok[base + l] = uint8_t(c.ok[l] != 0);
            }
        });
    }
    void eval_pdf_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const glm::vec3* wi, glm::vec3* f,
                       float* pdf) const override {
        if (ggx_.effectively_smooth()) { Material::eval_pdf_many(n, hits, wo, wi, f, pdf); return; }
        // Eight lanes at a time; the last group's padding repeats its last lane.
        simd::for_chunks<8>(n, [&](int base, int m, int) {
            CoatEval<simd::f8> e;
            for (int l = 0; l < 8; ++l) {
                const int i = base + std::min(l, m - 1);
                e.wox[l] = wo[i].x; e.woy[l] = wo[i].y; e.woz[l] = wo[i].z;
                e.wix[l] = wi[i].x; e.wiy[l] = wi[i].y; e.wiz[l] = wi[i].z;
                const glm::vec3 rho = color_(*hits[i]);
                for (int ch = 0; ch < 3; ++ch) { e.rho[ch][l] = rho[ch]; e.den[ch][l] = base_den(rho[ch]); }
            }
            rough_eval(e, ggx_, eta_);
            for (int l = 0; l < m; ++l) {
                f[base + l] = {e.f[0][l], e.f[1][l], e.f[2][l]};
                pdf[base + l] = e.pdf[l];
            }
        });
    }
    glm::vec3 albedo(const SurfaceHit& h) const override { return color_(h); }

private:
    // Probability of choosing the coat lobe: its Fresnel reflectance, kept
    // within [0.05, 0.95] so neither lobe starves.
    // Fo: the coat's Fresnel reflectance F(θo).
    static float p_specular(float Fo) { return std::clamp(Fo, 0.05f, 0.95f); }
    // The diffuse base's denominator π η² (1 - ρ F_dr,int) of one channel.
    // One function for both paths, its product-sum spelled out (no contraction choice).
    float base_den(float rho) const { return kPi * eta_ * eta_ * simd::fmadd(-rho, fdr_int_, 1.0f); }
    // A smooth coat's eval and pdf with wo, wi both in the upper hemisphere:
    // the diffuse base alone (the mirror lobe is a delta, never evaluated).
    // A rough coat's are rough_eval's (eval_pdf above).
    glm::vec3 smooth_eval_pdf_upper(const SurfaceHit& h, const glm::vec3& wi, float Fo, float ps, float* pdf) const {
        *pdf = (1 - ps) * wi.z * kInvPi;
        return diffuse(h, wi, Fo);
    }
    float pdf_upper(const glm::vec3& wo, const glm::vec3& wi, float ps) const {
        float p = (1 - ps) * wi.z * kInvPi;
        if (!ggx_.effectively_smooth()) p += ps * spec_pdf(wo, wi);
        return p;
    }
    glm::vec3 diffuse(const SurfaceHit& h, const glm::vec3& wi, float Fo) const {
        const glm::vec3 rho = color_(h);
        const float t = (1 - fresnel_dielectric(wi.z, eta_)) * (1 - Fo);
        return rho * t / glm::vec3(base_den(rho.x), base_den(rho.y), base_den(rho.z));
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

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext& ctx) {
    const float r = float(p.get_float("roughness"));
    return std::make_unique<CoatedDiffuse>(make_texture(p.get_texture("color"), ctx.textures),
                                           float(p.get_float("ior")), r * r);
}

MaterialRegistrar reg{"coated_diffuse", params(), make};

}  // namespace
}  // namespace snowfx::render
