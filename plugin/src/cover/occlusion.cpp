// Occlusion and flux: the fraction of the falling snow that reaches each
// surface sample. Rays toward the sky inside the fall cone (a rank-1 lattice,
// randomly shifted per sample: stratified for any ray count) are cast against
// every occluder; each unblocked ray contributes the cosine between the
// surface normal and the ray. Normalised by the same sum for a surface facing
// the fall, so an open surface facing the fall gets exactly 1, a tilted one
// cos(tilt) (flux-correct), a shaded one 0, with a soft penumbra in between.
// The rays of one sample start at one point in a narrow cone: they are traced
// as packets. Also here: which samples at the edge of the cover lie inside a
// solid (mark_inside), one ray straight up each.
#include "core/rng.h"
#include "cover/coverage.h"
#include "snowfx/common/constants.h"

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
        tbb::parallel_for(tbb::blocked_range<size_t>(0, c.positions.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
            if (ctx) ctx->check_cancel();
            // One vertex's fan of cone rays, traced together (RayScene::occluded_fan).
            std::vector<glm::vec3> dirs(rays);
            std::vector<double> ct(rays), cn(rays);
            std::vector<uint8_t> active(rays), blocked(rays);
            for (size_t v = r.begin(); v != r.end(); ++v) {
                const glm::dvec3 n = c.support[v];  // the face the snow rests on
                // (Computed under the mask too: the settling needs to know where the sky is open.)
                if (glm::length(n) == 0) { c.exposure[v] = 0; continue; }
                core::Rng rng(s.seed, core::kStreamOcclusion, (uint64_t(si) << 40) ^ v);
                const double shift1 = rng.uniform_double(), shift2 = rng.uniform_double();
                for (int k = 0; k < rays; ++k) {
                    // x mod 1 for x >= 0; x - floor(x) is exact there (what
                    // std::fmod returns, at a fraction of the cost).
                    const double x1 = (k + 0.5) / rays + shift1, x2 = k * golden + shift2;
                    const double u1 = x1 - std::floor(x1), u2 = x2 - std::floor(x2);
                    ct[k] = 1.0 - u1 * (1.0 - cos_spread);
                    const double st = std::sqrt(std::max(0.0, 1 - ct[k] * ct[k]));
                    const double phi = 2 * common::kPi * u2;
                    const glm::dvec3 d = st * std::cos(phi) * tu + st * std::sin(phi) * tv + ct[k] * axis;
                    cn[k] = glm::dot(n, d);
                    dirs[k] = glm::vec3(d);
                    active[k] = cn[k] > 0;  // rays the support faces away from add nothing
                    blocked[k] = 0;
                }
                if (s.occlusion)
                    scene.occluded_fan(c.positions[v] + c.normals[v] * offset, dirs.data(), active.data(), size_t(rays), 0.0f,
                                       1e30f, blocked.data());
                double open = 0, reached = 0;
                for (int k = 0; k < rays; ++k) {
                    open += ct[k];  // a surface facing the fall: cos to the axis
                    if (active[k] && !blocked[k]) reached += cn[k];
                }
                c.exposure[v] = float(reached / open);
            }
            size_t d = done.fetch_add(r.size()) + r.size();
            if (ctx) ctx->progress("cover: occlusion", double(d) / double(std::max<size_t>(total, 1)));
        });
    }
}

void mark_inside(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                 double scene_scale) {
    const glm::dvec3 axis = -s.fall_direction;
    const float offset = float(1e-5 * scene_scale);
    const double min_thickness = mesh_min_thickness(s);
    for (CoveredSurface& c : surfaces) {
        // Only closed_cover_mesh (meet_host) reads it, and only at a vertex
        // without snow in a triangle with a covered vertex: those get the ray.
        auto covered = [&](uint32_t v) { return c.thickness[v] > min_thickness; };
        c.inside.assign(c.positions.size(), 0);
        std::vector<uint8_t> asked(c.positions.size(), 0);
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            if (!covered(t[0]) && !covered(t[1]) && !covered(t[2])) continue;
            for (int k = 0; k < 3; ++k) asked[t[k]] |= !covered(t[k]);
        }
        tbb::parallel_for(tbb::blocked_range<size_t>(0, c.positions.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t v = r.begin(); v != r.end(); ++v) {
                // Inside a solid: the vertex faces the sky (an underside's own solid
                // is above it) and the first surface straight up is seen from
                // behind (a foot standing on it).
                if (!asked[v] || !(glm::dot(glm::dvec3(c.normals[v]), axis) > 0)) continue;
                const core::RayHit h = scene.intersect(c.positions[v] + glm::vec3(axis) * offset, glm::vec3(axis), 0.0f, 1e30f);
                c.inside[v] = h.hit && glm::dot(glm::dvec3(h.geometric_normal), axis) > 0;
            }
        });
    }
}

}  // namespace snowfx::plugin::cover
