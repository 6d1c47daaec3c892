#include "render/hit.h"

#include <cmath>

namespace snowfx::render {

glm::vec3 offset_ray_origin(const SurfaceHit& h, const glm::vec3& w) {
    const glm::vec3 n = h.ng;
    const float d = glm::dot(glm::abs(n), h.p_error);
    glm::vec3 offset = d * n;
    if (glm::dot(w, n) < 0) offset = -offset;
    glm::vec3 po = h.p + offset;
    // Round away from p so the offset survives the float addition.
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0) po[i] = std::nextafter(po[i], INFINITY);
        else if (offset[i] < 0) po[i] = std::nextafter(po[i], -INFINITY);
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
