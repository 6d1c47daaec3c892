// Unidirectional path tracer: next-event estimation with one light per
// vertex chosen in proportion to its power (FrameScene::light_pmf), BSDF
// sampling, both combined by MIS with the power heuristic for every
// non-delta light (infinite, sun, area); Russian
// roulette from the third vertex; subsurface walks through the material hook
// (subsurface.h).
#pragma once

#include "render/frame_scene.h"
#include "render/sampler.h"

#include <vector>

namespace snowfx::render {

struct PathResult {
    glm::vec3 L{0.0f};
    bool hit = false;             // camera ray hit geometry
    glm::vec3 albedo{0.0f}, normal{0.0f};
    float depth = 0;              // distance camera -> first hit (m)
    uint32_t object_id = 0;
    uint64_t rays = 0;            // rays cast (closest-hit + shadow)
};

// Benchmark hook: when set, every ray the integrator casts is appended here
// (occlusion rays with shadow = true). Single-threaded renders only.
struct RecordedRay { Ray ray; bool shadow; };
extern std::vector<RecordedRay>* g_ray_log;

PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth);

// The same path when the camera ray has already been intersected (in a
// packet, render_frame): camera_hit is its closest hit, nullptr if it
// escaped. The camera ray is still counted (and logged) here: it was cast.
PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, const SurfaceHit* camera_hit, Sampler& sampler,
                      int max_depth);

}  // namespace snowfx::render
