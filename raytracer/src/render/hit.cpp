#include "render/hit.h"

#include <cmath>
#include <cstring>

namespace snowfx::render {

namespace {

// std::nextafter(v, ±INFINITY) without the libm call (pbrt's NextFloatUp /
// NextFloatDown): the same values for every finite v, ±0 included (for a
// denormal v only when denormals are not treated as zero, as render threads do).
float next_float_up(float v) {
    if (std::isinf(v) && v > 0) return v;
    if (v == 0) v = 0.0f;  // -0 -> +0: the next float up is the smallest positive one
    uint32_t b;
    std::memcpy(&b, &v, 4);
    b = v >= 0 ? b + 1 : b - 1;
    std::memcpy(&v, &b, 4);
    return v;
}
float next_float_down(float v) {
    if (std::isinf(v) && v < 0) return v;
    if (v == 0) v = -0.0f;
    uint32_t b;
    std::memcpy(&b, &v, 4);
    b = v <= 0 ? b + 1 : b - 1;
    std::memcpy(&v, &b, 4);
    return v;
}

}  // namespace

glm::vec3 offset_ray_origin(const SurfaceHit& h, const glm::vec3& w) {
    const glm::vec3 n = h.ng;
    const float d = glm::dot(glm::abs(n), h.p_error);
    glm::vec3 offset = d * n;
    if (glm::dot(w, n) < 0) offset = -offset;
    glm::vec3 po = h.p + offset;
    // Round away from p so the offset survives the float addition.
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0) po[i] = next_float_up(po[i]);
        else if (offset[i] < 0) po[i] = next_float_down(po[i]);
    }
    return po;
}

Ray spawn_ray(const SurfaceHit& h, const glm::vec3& w) {
    Ray r;
    r.o = offset_ray_origin(h, w);
    r.d = w;
    r.time = h.time;
    return r;
}

Ray spawn_ray_to(const SurfaceHit& h, const glm::vec3& q) {
    Ray r;
    r.o = offset_ray_origin(h, q - h.p);
    r.d = q - r.o;
    r.tmax = 1.0f - 1e-4f;  // q itself lies on the light: stop just short
    r.time = h.time;
    return r;
}

}  // namespace snowfx::render
