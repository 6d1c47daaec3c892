// Trowbridge-Reitz (GGX) microfacet distribution with visible-normal
// sampling, and exact Fresnel equations (pbrt-v4, chapter 9). Local frame:
// z = shading normal.
#pragma once

#include <glm/glm.hpp>
#include <complex>

namespace snowfx::render {

inline float cos_theta(const glm::vec3& w) { return w.z; }
inline float abs_cos_theta(const glm::vec3& w) { return w.z < 0 ? -w.z : w.z; }
inline bool same_hemisphere(const glm::vec3& a, const glm::vec3& b) { return a.z * b.z > 0; }
inline glm::vec3 reflect_z(const glm::vec3& wo) { return {-wo.x, -wo.y, wo.z}; }

// Unpolarised Fresnel reflectance of a dielectric interface; cos_i may be
// negative (incident from the inside); eta = n_inside / n_outside.
float fresnel_dielectric(float cos_i, float eta);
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
    float D(const glm::vec3& wm) const;
    float lambda(const glm::vec3& w) const;
    float G1(const glm::vec3& w) const { return 1 / (1 + lambda(w)); }
    float G(const glm::vec3& wo, const glm::vec3& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    // Density of visible normals seen from w.
    float D_visible(const glm::vec3& w, const glm::vec3& wm) const;
    float pdf(const glm::vec3& w, const glm::vec3& wm) const { return D_visible(w, wm); }
    glm::vec3 sample_wm(const glm::vec3& w, glm::vec2 u) const;

private:
    float a_;
};

}  // namespace snowfx::render
