// Occlusion and flux: the fraction of the falling snow that reaches each
// surface sample. Rays toward the sky inside the fall cone (a rank-1 lattice,
// randomly shifted per sample: stratified for any ray count) are cast against
// every occluder; each unblocked ray contributes the cosine between the
// surface normal and the ray. Normalised by the same sum for a surface facing
// the fall, so an open surface facing the fall gets exactly 1, a tilted one
// cos(tilt) (flux-correct), a shaded one 0, with a soft penumbra in between.
#include "core/rng.h"
#include "cover/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

namespace snowfx::plugin::cover {

void build_occluder_scene(core::RayScene& scene, const std::vector<CoveredSurface>& surfaces,
                          const std::vector<InputMesh>& meshes) {
    for (const auto& c : surfaces) scene.add_mesh(c.positions, c.indices);
    for (const auto& m : meshes)
        if ((m.flags & SNOWFX_MESH_OCCLUDER) && !(m.flags & SNOWFX_MESH_TARGET)) scene.add_mesh(m.positions, m.indices);
    scene.commit();
}

namespace {

void basis(const glm::dvec3& a, glm::dvec3& t, glm::dvec3& b) {
    glm::dvec3 h = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    t = glm::normalize(glm::cross(h, a));
    b = glm::cross(a, t);
}

}  // namespace

void compute_exposure(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                      double scene_scale, const Context* ctx) {
    const glm::dvec3 axis = -s.fall_direction;  // toward the sky
    glm::dvec3 tu, tv;
    basis(axis, tu, tv);
    const double cos_spread = std::cos(glm::radians(s.spread_deg));
    const int rays = s.spread_deg > 0 ? s.rays : 1;  // a zero cone has one direction
    const double golden = 0.6180339887498949;
    const float offset = float(1e-5 * scene_scale);

    size_t total = 0;
    for (const auto& c : surfaces) total += c.positions.size();
    std::atomic<size_t> done{0};
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        c.inside.assign(c.positions.size(), 0);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, c.positions.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
            if (ctx) ctx->check_cancel();
            for (size_t v = r.begin(); v != r.end(); ++v) {
                {
                    // Inside a solid: the vertex faces the sky (an underside's own
                    // solid is above it) and the first surface straight up is
                    // seen from behind (a foot standing on it).
                    if (glm::dot(glm::dvec3(c.normals[v]), axis) > 0) {
                        const core::RayHit h = scene.intersect(c.positions[v] + glm::vec3(axis) * offset, glm::vec3(axis), 0.0f, 1e30f);
                        c.inside[v] = h.hit && glm::dot(glm::dvec3(h.geometric_normal), axis) > 0;
                    }
                }
                const glm::dvec3 n = c.support[v];  // the face the snow rests on
                // (Computed under the mask too: the settling needs to know where the sky is open.)
                if (glm::length(n) == 0) { c.exposure[v] = 0; continue; }
                core::Rng rng(s.seed, core::kStreamOcclusion, (uint64_t(si) << 40) ^ v);
                const double shift1 = rng.uniform_double(), shift2 = rng.uniform_double();
                double open = 0, reached = 0;
                const glm::vec3 origin = c.positions[v] + c.normals[v] * offset;
                for (int k = 0; k < rays; ++k) {
                    double u1 = std::fmod((k + 0.5) / rays + shift1, 1.0);
                    double u2 = std::fmod(k * golden + shift2, 1.0);
                    double ct = 1.0 - u1 * (1.0 - cos_spread), st = std::sqrt(std::max(0.0, 1 - ct * ct));
                    double phi = 2 * M_PI * u2;
                    glm::dvec3 d = st * std::cos(phi) * tu + st * std::sin(phi) * tv + ct * axis;
                    open += ct;  // a surface facing the fall: cos to the axis
                    double cn = glm::dot(n, d);
                    if (cn <= 0) continue;
                    if (s.occlusion && scene.occluded(origin, glm::vec3(d), 0.0f, 1e30f)) continue;
                    reached += cn;
                }
                c.exposure[v] = float(reached / open);
            }
            size_t d = done.fetch_add(r.size()) + r.size();
            if (ctx) ctx->progress("cover: occlusion", double(d) / double(std::max<size_t>(total, 1)));
        });
    }
}

}  // namespace snowfx::plugin::cover
