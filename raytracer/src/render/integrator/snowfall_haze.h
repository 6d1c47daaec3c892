// Distant snowfall as a homogeneous participating medium: independently
// placed flakes, each drawn as the disc that stands for it (particle_lod.h).
//
// A ray in direction ω meets discs of area A and normal n at the rate
// n_v·A·|n·ω| per metre (n_v flakes per m³), so the medium's extinction is
//   σ_t(ω) = n_v·⟨A·|n·ω|⟩
// over the flakes (tabulated over directions: σ_t(ω) = σ_t(−ω)), and light
// crossing a length L of it keeps exp(−σ_t·L): for flakes placed
// independently this is exactly the expected transmittance of the discs
// themselves. A flake met along a ray is flake i with probability
// ∝ A_i·|n_i·ω|; it scatters as the surface it is: the ray's hit becomes a
// point of that flake's material with normal n_i turned towards the ray (so
// the path tracer lights and bounces it like the discs and meshes nearer the
// camera: the same albedo, the same reflection only, no phase function to
// fit). Distances are sampled in proportion to σ_t·exp(−σ_t·t) (one uniform
// number), so a ray passes unscattered with probability exp(−τ) and carries
// no weight change either way.
//
// Region: medium_min..max minus (particle_min..max ∩ the ball of `radius`
// about `centre`), where the particles are drawn one by one.
#pragma once

#include "render/geometry/hit.h"
#include "render/geometry/particle_lod.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace snowfx::render {

class SnowfallHaze {
public:
    // material_index(name) -> the frame's material index.
    SnowfallHaze(const HazeDesc& desc, const std::function<int(const std::string&)>& material_index);

    // σ_t (per metre) along the unit direction w.
    float sigma_t(const glm::vec3& w) const;
    // The same without the table: the mean over every disc (tests, and the table's nodes).
    double sigma_t_exact(const glm::vec3& w) const;
    // Parts of the ray's [0, tmax] inside the medium (ray parameter, d need not
    // be unit): returns how many (0..2) into t0[], t1[].
    int intervals(const Ray& ray, float tmax, float t0[2], float t1[2]) const;
    // exp(−optical depth) over [0, tmax].
    float transmittance(const Ray& ray, float tmax) const;
    // Free flight over [0, tmax] with uniform u: true and *t if the ray is
    // scattered there (probability 1 − transmittance).
    bool sample_distance(const Ray& ray, float tmax, float u, float* t) const;
    // The flake met at ray parameter t: a hit of its material, normal towards
    // the ray's origin. `u` picks the flake (any uniform number).
    void flake_hit(const Ray& ray, float t, float u, SurfaceHit* hit) const;
    uint32_t object_id() const { return object_id_; }

private:
    float optical_depth_per_t(const Ray& ray) const;  // σ_t(d/|d|)·|d|
    glm::vec3 medium_min_, medium_max_, particle_min_, particle_max_, centre_;
    float radius_;
    double density_;
    std::vector<glm::vec4> discs_;     // normal, area
    std::vector<int> material_;        // per disc: frame material
    std::vector<double> area_cdf_;     // picks a disc ∝ area
    // σ_t on (μ = |w.y|, φ) nodes over the upper hemisphere, bilinear.
    static constexpr int kMu = 65, kPhi = 128;
    std::vector<float> table_;
    uint32_t object_id_ = 0;
};

}  // namespace snowfx::render
