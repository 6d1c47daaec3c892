#include "render/materials/object_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snowfx::render {
namespace {

constexpr double kFloatRoundoff = std::numeric_limits<float>::epsilon() * 0.5;

double max_abs(const glm::dvec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

ObjectBoundary::ObjectBoundary(const ObjectTracer& tracer, const std::vector<std::unique_ptr<Material>>* hosts)
    : tracer_(tracer), hosts_(hosts), slack_(1e-5 * double(tracer.extent())),
      inset_(8 * kFloatRoundoff * double(tracer.extent())) {}

media::BoundaryHit ObjectBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    const bool from_entry = first_;
    first_ = false;
    SurfaceHit h;
    double t = 0;
    const bool own = tracer_.intersect(o, d, t_max, from_entry, &h, &t);
    media::BoundaryHit b;
    if (hosts_ && host_contact(o, d, t_max, own ? &h : nullptr, t, &b)) return b;
    reflected_ = false;
    if (!own) return {};
    if (glm::dot(glm::dvec3(h.ng), d) < 0) { h.ng = -h.ng; h.ns = -h.ns; }
    if (glm::dot(h.ns, h.ng) < 0) h.ns = h.ng;
    last_ = h;
    b.hit = true;
    b.t = t;
    b.point = glm::dvec3(h.p);
    b.normal = glm::dvec3(h.ng);
    return b;
}

bool ObjectBoundary::host_contact(const glm::dvec3& o, const glm::dvec3& d, double t_max, const SurfaceHit* own,
                                  double t_own, media::BoundaryHit* b) const {
    const SurfaceHit* skip = reflected_ ? &last_contact_ : nullptr;
    const double rounding = 2 * kFloatRoundoff * max_abs(o);  // of the float world query's origin
    const double reach = own ? t_own + slack_ + rounding : t_max;
    SurfaceHit c;
    double tc = 0;
    bool found = tracer_.contact(o - rounding * d, d, reach + rounding, skip, &c, &tc);
    tc -= rounding;
    // Behind the origin only a surface the walk moves into counts (a host
    // it is leaving, a rounding behind it, is not met again).
    if (found && tc < 0 && glm::dot(glm::dvec3(c.ng), d) >= 0) found = tracer_.contact(o, d, reach, skip, &c, &tc);
    if (!found) return false;
    tc = std::max(tc, 0.0);
    const Material* m =
        c.material >= 0 && size_t(c.material) < hosts_->size() ? (*hosts_)[size_t(c.material)].get() : nullptr;
    if (!m) return false;
    b->hit = true;
    b->opaque = true;
    b->reflectance = glm::clamp(glm::dvec3(m->albedo(c)), 0.0, 1.0);
    // Out of the medium = into the host: along the ray.
    const glm::dvec3 ng(c.ng);
    const glm::dvec3 n_out = glm::dot(ng, d) > 0 ? ng : -ng;
    b->normal = n_out;
    // A host at (or a rounding behind) the object's own crossing reflects
    // there; the walk carries on from just inside.
    b->t = own && tc >= t_own ? t_own : tc;
    b->point = o + b->t * d - inset_ * n_out;
    last_contact_ = c;
    reflected_ = true;
    return true;
}

}  // namespace snowfx::render
