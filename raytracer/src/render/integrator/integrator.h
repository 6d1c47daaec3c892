// Unidirectional path tracer: next-event estimation with one light per
// vertex chosen in proportion to its power (FrameScene::light_pmf), BSDF
// sampling, both combined by MIS with the power heuristic for every
// non-delta light (infinite, sun, area); Russian
// roulette from the third vertex; subsurface walks through the material hook
// (subsurface.h); distant snowfall as a medium whose scattering events are
// flake surfaces (snowfall_haze.h), shadow rays weighted by its transmittance.
//
// Paths run as a wavefront (PathTracer): a batch of paths (a tile's pixels)
// advances one bounce at a time through stages over all its live paths
// (integrator.cpp; the stages in path_stages.h). Each path keeps its own Sampler and draws its dimensions
// in the order a path traced alone draws them, and its radiance sums are
// added in the same order: a path's result does not depend on the batch it
// ran in (trace_path is a batch of one).
#pragma once

#include "render/frame_scene.h"
#include "render/sampling/sampler.h"

#include <atomic>
#include <memory>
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

// Benchmark hook: when set, every ray the integrator casts is appended here,
// in the order cast (occlusion rays with shadow = true). Single-threaded
// renders only.
struct RecordedRay { Ray ray; bool shadow; };
extern std::vector<RecordedRay>* g_ray_log;

// Benchmark hook (bench_render --ab NAME): the switch of the one change under
// test, so that both versions run in one binary and in one frame
// (docs/ray-rate.md, "Comparing two versions"). kAbSwitch names it ("" when
// no change is under test); the change's code reads t_ab_variant, the
// variant the calling render thread runs (0: A, the code as it was; 1: B).
// Per tile the frame sets it from g_ab: every tile runs frame_variant, or,
// with checkerboard, tiles with tile x + tile y even run frame_variant and
// the others the other one, each tile's thread CPU time added to ns[its
// variant]; a_only runs A whatever the tile's label (an A/A run: the noise
// floor). Set g_ab between frames only. A switch lives only while its change
// is under test.
struct AbTest {
    int frame_variant = 0;
    bool checkerboard = false;
    bool a_only = false;
    std::atomic<uint64_t> ns[2] = {0, 0};
};
extern const char* const kAbSwitch;
extern AbTest g_ab;
extern thread_local int t_ab_variant;

struct PathStages;

// Traces batches of paths; one per thread (it holds the batch's state).
class PathTracer {
public:
    PathTracer(const FrameScene& fs, int max_depth);
    ~PathTracer();
    PathTracer(const PathTracer&) = delete;
    PathTracer& operator=(const PathTracer&) = delete;

    // Traces the paths k < n with active[k], from camera_rays[k] (unit
    // directions, as Camera::generate makes them) with
    // samplers[k] (positioned at the path's first dimension after the camera
    // sample), into results[k]. camera_blocks: lanes 16j .. 16j+15 are one
    // coherent block of camera rays, intersected as one Embree packet (n a
    // multiple of 16); otherwise camera rays are intersected one by one.
    void trace(int n, const Ray* camera_rays, const bool* active, Sampler* const* samplers, bool camera_blocks,
               PathResult* results);
    // Spread (rad) of the camera rays' pixel cones (Camera::pixel_spread):
    // hits along a camera ray and its mirror/refraction chain get
    // SurfaceHit::footprint = spread x distance; 0 (the default): not tracked.
    void set_pixel_spread(float spread);

private:
    std::unique_ptr<PathStages> stages_;
};

// One path alone (a batch of one); camera_ray.d is a unit vector.
PathResult trace_path(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth,
                      float pixel_spread = 0);

}  // namespace snowfx::render
