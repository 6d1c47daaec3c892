// Trowbridge-Reitz (GGX) microfacet distribution with visible-normal
// sampling, and exact Fresnel equations (pbrt-v4, chapter 9). Local frame:
// z = shading normal.
#pragma once

#include "render/perf/simd8.h"
#include "render/sampling/sampling.h"

#include <glm/glm.hpp>
#include <cmath>
#include <complex>
#include <limits>

namespace snowfx::render {

inline float cos_theta(const glm::vec3& w) { return w.z; }
inline float abs_cos_theta(const glm::vec3& w) { return w.z < 0 ? -w.z : w.z; }
inline bool same_hemisphere(const glm::vec3& a, const glm::vec3& b) { return a.z * b.z > 0; }
inline glm::vec3 reflect_z(const glm::vec3& wo) { return {-wo.x, -wo.y, wo.z}; }

// The kernels below are written once over the float type F (float for one
// lane, simd::f8 for eight: docs/renderer.md, "Writing a kernel once"), every
// product feeding a sum spelled simd::fmadd. The float instance is what
// eval() and pdf() call, the f8 one the coated material's sample_many().

// Unpolarised Fresnel reflectance of a dielectric interface; cos_i may be
// negative (incident from the inside); eta = n_inside / n_outside.
template <class F>
F fresnel_dielectric(F cos_i, float eta);
// Conductor with complex index eta + i k (per channel).
float fresnel_complex(float cos_i, std::complex<float> eta);
glm::vec3 fresnel_conductor(float cos_i, const glm::vec3& eta, const glm::vec3& k);

// Refracts wi about n (same side as wi); eta relative. Returns false on total internal reflection.
bool refract(const glm::vec3& wi, glm::vec3 n, float eta, float* etap, glm::vec3* wt);

class GGX {
public:
    explicit GGX(float alpha) : a_(alpha < 1e-4f ? 1e-4f : alpha) {}
    bool effectively_smooth() const { return a_ < 1e-3f; }
    float alpha() const { return a_; }
    // The normal distribution and Smith's Λ, from the cosine of wm's or w's
    // angle to the normal: one lane or eight (F).
    template <class F>
    F D(F cos_m) const;
    template <class F>
    F lambda(F cos_theta) const;
    float D(const glm::vec3& wm) const { return D(wm.z); }
    float lambda(const glm::vec3& w) const { return lambda(w.z); }
    float G1(const glm::vec3& w) const { return 1 / (1 + lambda(w)); }
    float G(const glm::vec3& wo, const glm::vec3& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    // Density of visible normals seen from w.
    inline float D_visible(const glm::vec3& w, const glm::vec3& wm) const;
    float pdf(const glm::vec3& w, const glm::vec3& wm) const { return D_visible(w, wm); }
    glm::vec3 sample_wm(const glm::vec3& w, glm::vec2 u) const;

private:
    float a_;
};

// Inline: the coated and dielectric BSDFs evaluate these several times per vertex.
template <class F>
F fresnel_dielectric(F cos_i, float eta) {
    using simd::broadcast;
    using simd::fmadd;
    const F one = broadcast<F>(1.0f);
    cos_i = simd::min(simd::max(cos_i, broadcast<F>(-1.0f)), one);  // std::clamp
    // From the inside (cos_i < 0): the relative index inverts.
    const F e = simd::select(cos_i < 0.0f, broadcast<F>(1 / eta), broadcast<F>(eta));
    const F c = simd::abs(cos_i);
    const F sin2_t = fmadd(-c, c, one) / (e * e);
    const F cos_t = simd::sqrt(simd::max(broadcast<F>(0.0f), 1.0f - sin2_t));
    const F r_parl = fmadd(e, c, -cos_t) / fmadd(e, c, cos_t);
    const F r_perp = fmadd(-e, cos_t, c) / fmadd(e, cos_t, c);
    return simd::select(sin2_t >= 1.0f, one, fmadd(r_parl, r_parl, r_perp * r_perp) / 2.0f);  // 1: total internal reflection
}

template <class F>
F GGX::D(F cos_m) const {
    using simd::broadcast;
    const F zero = broadcast<F>(0.0f);
    const float alpha2 = a_ * a_;
    const F c2 = cos_m * cos_m;
    const F tan2 = simd::max(zero, simd::fmadd(-cos_m, cos_m, broadcast<F>(1.0f))) / c2;
    const F e = tan2 / alpha2;
    const F d = 1.0f / (kPi * alpha2 * (c2 * c2) * (1.0f + e) * (1.0f + e));
    return simd::select((c2 <= 0.0f) | (tan2 > std::numeric_limits<float>::max()), zero, d);
}

template <class F>
F GGX::lambda(F cos_theta) const {
    using simd::broadcast;
    const F one = broadcast<F>(1.0f), zero = broadcast<F>(0.0f);
    const F c2 = cos_theta * cos_theta;
    const F tan2 = simd::max(zero, simd::fmadd(-cos_theta, cos_theta, one)) / c2;
    const F l = (simd::sqrt(simd::fmadd(broadcast<F>(a_ * a_), tan2, one)) - 1.0f) / 2.0f;
    return simd::select((c2 <= 0.0f) | (tan2 > std::numeric_limits<float>::max()), zero, l);
}

inline float GGX::D_visible(const glm::vec3& w, const glm::vec3& wm) const {
    const float c = abs_cos_theta(w);
    if (c == 0) return 0;
    return G1(w) / c * D(wm) * std::abs(glm::dot(w, wm));
}

}  // namespace snowfx::render
