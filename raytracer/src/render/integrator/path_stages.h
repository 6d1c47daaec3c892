// The wavefront's state: one PathState per lane of a batch, and PathStages,
// the stages a bounce of every live path runs through (integrator.cpp says
// in what order). Internal to the integrator: the stages are defined by
// concept, the rays cast in stage_intersect.cpp, the vertices shaded and
// lights sampled in stage_shade.cpp, the BSDFs sampled and the paths
// continued in stage_scatter.cpp; each stage is one call per bounce over
// all its lanes, so the per-lane work stays inside one translation unit.
#pragma once

#include "render/integrator/integrator.h"
#include "render/sampling/sampling.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace snowfx::render {

inline bool is_black(const glm::vec3& v) { return !(v.x > 0 || v.y > 0 || v.z > 0); }
inline bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// One path between stages.
struct PathState {
    Ray ray;                    // next closest-hit ray (unless at_exit)
    SurfaceHit hit;             // current vertex (kept across bounces, as a lone path's)
    EmbreeHit embree_hit;       // stage (a): Embree's answer for `ray`
    bool found = false;         // stage (a): `ray` hit something
    const Material* mat = nullptr;
    glm::vec3 beta{1.0f};
    glm::vec3 wo{0.0f};
    bool specular = true;       // previous scattering was a delta lobe (or the camera)
    float prev_pdf = 0;         // solid-angle pdf of the previous BSDF sample
    glm::vec3 prev_p{0.0f};
    bool at_exit = false;       // current vertex is a subsurface exit (already found)
    bool split_exit = false;    // the walk split its exit: the next escape skips pmf-0 infinite lights (subsurface.h)
    // The camera pixel's ray cone: spread (rad; 0 once a rough bounce has
    // widened it past tracking) and width at the ray's origin (m).
    float cone_spread = 0, cone_width = 0;
    // Shading frame of the vertex, from (b) to (d).
    Frame frame{glm::vec3(0, 0, 1)};
    glm::vec3 wo_l{0.0f};
    float wo_side = 0;
    // Queued next-event estimate, added in (c) if `shadow` is unoccluded:
    // beta·f·L times the MIS weight over p_select·pdf.
    Ray shadow;
    glm::vec3 shadow_L{0.0f};
    bool shadow_coherent = false;    // towards a coherent light (the sun)
    Sampler* sampler = nullptr;
    PathResult* r = nullptr;
};

struct PathStages {
    const FrameScene& fs;
    const RenderGeometry& geo;
    const int max_depth;
    const bool has_lights;
    float pixel_spread = 0;
    std::vector<PathState> paths;
    std::vector<int> live, next_live, shadow_queue;
    std::vector<int> nee_lanes;            // (b): paths that sample a light
    std::vector<int> roulette_lanes;       // (d): paths that play Russian roulette
    std::vector<Sampler*> draw_samplers;   // draw(): the lanes' samplers
    std::vector<float> u1;                 // draw(): per lane, a 1D then a 2D dimension
    std::vector<glm::vec2> u2;
    std::vector<LightSample> light_samples;  // sample_lights(): per NEE lane
    std::vector<float> chosen_pmf;
    std::vector<int> chosen_light, light_slot, light_end, by_light;  // sample_lights(): lanes grouped by light
    std::vector<const SurfaceHit*> batch_refs;              // sample_lights(): one light's lanes
    std::vector<glm::vec2> batch_u;
    std::vector<LightSample*> batch_out;
    std::vector<int> escaped;                               // shade_escapes(): lanes whose ray left the scene
    std::vector<glm::vec3> nee_wi, batch_wi, batch_f;       // eval_light_bsdfs(): per NEE lane, grouped by material
    std::vector<float> batch_pdf;
    std::vector<int> nee_group, nee_slot, nee_end;
    std::vector<glm::vec3> escape_dir, escape_Le;
    std::vector<float> escape_pdf;
    std::vector<BSDFSample> bsdf_samples;    // sample_bsdfs(): per live lane, grouped by material
    std::vector<uint8_t> bsdf_sampled;
    std::vector<int> bsdf_group, bsdf_slot, material_end;  // sample_bsdfs(): lanes grouped by material
    std::vector<glm::vec3> batch_wo;             // sample_bsdfs(): one material's lanes
    std::vector<float> batch_uc;

    PathStages(const FrameScene& f, int depth)
        : fs(f), geo(*f.geometry), max_depth(depth), has_lights(!f.lights.empty()) {}

    // The whole wavefront (integrator.cpp).
    void trace(int n, const Ray* camera_rays, const bool* active, Sampler* const* samplers, bool camera_blocks,
               PathResult* results);

    // (a), (a'), (c): the rays (stage_intersect.cpp).
    void cast(PathState& ps, const Ray& ray, bool shadow) {
        ++ps.r->rays;
        if (g_ray_log) g_ray_log->push_back({ray, shadow});
    }
    void intersect_camera(int n, bool blocks);
    void build_hit(PathState& ps);
    void intersect_rays();
    void scatter_in_hazes();
    void occlude(bool packets);

    // (b): the vertices (stage_shade.cpp).
    void shade_vertices(int depth);
    void shade_escapes();
    bool shade(PathState& ps, int depth);
    void sample_lights();
    void eval_light_bsdfs();
    void shade_light(PathState& ps, const LightSample& ls, float p_select, const glm::vec3& wi_l,
                     const glm::vec3& f_bsdf, float bsdf_pdf);
    float haze_transmittance(const Ray& r) const;

    // (d): the next directions (stage_scatter.cpp).
    void scatter_all(int depth);
    void draw(const std::vector<int>& lanes);
    void draw_2d_only(const std::vector<int>& lanes);
    void gather_samplers(const std::vector<int>& lanes);
    void sample_bsdfs();
    bool scatter(PathState& ps, int depth, const BSDFSample& bs, bool sampled);
    void roulette();
};

}  // namespace snowfx::render
