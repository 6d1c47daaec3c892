#include "render/materials/object_boundary.h"

namespace snowfx::render {

media::BoundaryHit ObjectBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    const bool from_entry = first_;
    first_ = false;
    SurfaceHit h;
    double t = 0;
    if (!tracer_.intersect(o, d, t_max, from_entry, &h, &t)) return {};
    if (glm::dot(glm::dvec3(h.ng), d) < 0) { h.ng = -h.ng; h.ns = -h.ns; }
    if (glm::dot(h.ns, h.ng) < 0) h.ns = h.ng;
    last_ = h;
    media::BoundaryHit b;
    b.hit = true;
    b.t = t;
    b.point = glm::dvec3(h.p);
    b.normal = glm::dvec3(h.ng);
    return b;
}

}  // namespace snowfx::render
