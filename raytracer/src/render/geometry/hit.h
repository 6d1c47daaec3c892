// Rays and surface hits as the integrator, materials and lights see them
// (world space, metres). A hit carries a conservative bound on the error of
// its position so that rays leaving it can be offset just enough to never
// re-hit the same surface, at any scale (pbrt-v4, "Robust spawned rays").
#pragma once

#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace snowfx { struct TriangleMesh; }

namespace snowfx::render {

struct Ray {
    glm::vec3 o{0.0f}, d{0.0f, 0.0f, 1.0f};  // d need not be unit
    float tmax = 1e30f;
    float time = 0.0f;  // fraction of the shutter interval, [0, 1]
};

struct SurfaceHit {
    glm::vec3 p{0.0f};        // world position
    glm::vec3 p_error{0.0f};  // per-axis absolute error bound of p
    glm::vec3 ng{0.0f, 0.0f, 1.0f};  // unit geometric normal (world; winding side, not flipped)
    glm::vec3 ns{0.0f, 0.0f, 1.0f};  // unit shading normal, same side as ng
    glm::vec2 uv{0.0f};
    float t = 0.0f;           // ray parameter of the hit
    float time = 0.0f;        // ray time
    uint32_t prim_id = 0;
    uint32_t object_id = 0;   // for the object-id AOV
    int object = -1;          // index of the render object (RenderGeometry::objects)
    int material = -1;        // index into the frame's material list
    uint32_t instance = 0;    // instance index within an instance set
    uint32_t prototype = 0;   // prototype index within an instance set
    // Triangle hits: the mesh and barycentrics (b1, b2) of prim_id, for
    // vertex-attribute textures; nullptr for non-mesh hits (spheres).
    const TriangleMesh* mesh = nullptr;
    glm::vec2 bary{0.0f};
    // Width (m) of the camera pixel's ray cone where it meets this hit, for
    // materials whose look depends on how much surface a pixel sees
    // (glints); 0: not tracked (after a rough bounce the cone is wide).
    float footprint = 0.0f;
};

// Spawning rays is inline: every path vertex spawns two (shadow, bounce).
namespace detail {

// std::nextafter(v, ±INFINITY) without the libm call (pbrt's NextFloatUp /
// NextFloatDown): the same values for every finite v, ±0 included (for a
// denormal v only when denormals are not treated as zero, as render threads do).
inline float next_float_up(float v) {
    if (std::isinf(v) && v > 0) return v;
    if (v == 0) v = 0.0f;  // -0 -> +0: the next float up is the smallest positive one
    uint32_t b;
    std::memcpy(&b, &v, 4);
    b = v >= 0 ? b + 1 : b - 1;
    std::memcpy(&v, &b, 4);
    return v;
}
inline float next_float_down(float v) {
    if (std::isinf(v) && v < 0) return v;
    if (v == 0) v = -0.0f;
    uint32_t b;
    std::memcpy(&b, &v, 4);
    b = v <= 0 ? b + 1 : b - 1;
    std::memcpy(&v, &b, 4);
    return v;
}

}  // namespace detail

// Origin for a ray leaving `h` in direction w: p pushed along ng, to the side
// of w, by the projected error bound, then rounded away from p. Each product
// that feeds a sum is one std::fma (rounded once), so no contraction is left
// for the compiler to choose per caller: a path traced alone and in a batch
// spawn the same origins (integrator/path_math.h).
inline glm::vec3 offset_ray_origin(const SurfaceHit& h, const glm::vec3& w) {
    const glm::vec3 n = h.ng, e = h.p_error;
    const float d = std::fma(std::abs(n.z), e.z, std::fma(std::abs(n.y), e.y, std::abs(n.x) * e.x));
    const float side = std::fma(w.z, n.z, std::fma(w.y, n.y, w.x * n.x)) < 0 ? -d : d;
    glm::vec3 po;
    // Round away from p so the offset survives the float addition.
    for (int i = 0; i < 3; ++i) {
        po[i] = std::fma(side, n[i], h.p[i]);
        const float offset = side * n[i];
        if (offset > 0) po[i] = detail::next_float_up(po[i]);
        else if (offset < 0) po[i] = detail::next_float_down(po[i]);
    }
    return po;
}

// Ray from h towards direction w / towards point q (shadow rays stop short of q),
// written field by field into *r: the integrator's path state spawns in place
// (a returned Ray copied into it went through a stack temporary whose 16-byte
// reloads stalled on store forwarding, perf).
inline void spawn_ray(const SurfaceHit& h, const glm::vec3& w, Ray* r) {
    r->o = offset_ray_origin(h, w);
    r->d = w;
    r->tmax = Ray().tmax;
    r->time = h.time;
}

inline void spawn_ray_to(const SurfaceHit& h, const glm::vec3& q, Ray* r) {
    const glm::vec3 o = offset_ray_origin(h, q - h.p);
    r->o = o;
    r->d = q - o;
    r->tmax = 1.0f - 1e-4f;  // q itself lies on the light: stop just short
    r->time = h.time;
}

inline Ray spawn_ray(const SurfaceHit& h, const glm::vec3& w) {
    Ray r;
    spawn_ray(h, w, &r);
    return r;
}

inline Ray spawn_ray_to(const SurfaceHit& h, const glm::vec3& q) {
    Ray r;
    spawn_ray_to(h, q, &r);
    return r;
}

}  // namespace snowfx::render
