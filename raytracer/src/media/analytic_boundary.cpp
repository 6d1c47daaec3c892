#include "media/analytic_boundary.h"

#include <algorithm>
#include <cmath>

namespace snowfx::media {

namespace {
BoundaryHit make_hit(const glm::dvec3& o, const glm::dvec3& d, double t, const glm::dvec3& n) {
    BoundaryHit h;
    h.hit = true;
    h.t = t;
    h.point = o + t * d;
    h.normal = n;
    return h;
}
}  // namespace

// The walk starts on y = 0 heading down: only upward rays can hit the plane.
BoundaryHit HalfSpaceBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    if (d.y <= 0.0) return {};
    double t = -o.y / d.y;
    if (t <= 0.0 || t > t_max) return {};
    return make_hit(o, d, t, {0, 1, 0});
}

BoundaryHit SlabBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    if (d.y == 0.0) return {};
    bool up = d.y > 0.0;
    double t = up ? -o.y / d.y : (-thickness_ - o.y) / d.y;
    if (t <= 0.0 || t > t_max) return {};
    return make_hit(o, d, t, up ? glm::dvec3(0, 1, 0) : glm::dvec3(0, -1, 0));
}

// From inside (or on) the sphere: the far root of |o + t d - c| = R.
BoundaryHit SphereBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    glm::dvec3 oc = o - centre_;
    double b = glm::dot(oc, d);
    double c = glm::dot(oc, oc) - radius_ * radius_;
    double disc = b * b - c;
    if (disc < 0.0) return {};
    double t = -b + std::sqrt(disc);
    if (t <= 1e-12 * radius_ || t > t_max) return {};
    glm::dvec3 p = o + t * d;
    return make_hit(o, d, t, glm::normalize(p - centre_));
}

// Distances, less a rounding margin (the walk's positions are sums of many
// steps; the intersections above are exact in double).
namespace {
double bounded(double d, double scale, double r_max) {
    return std::clamp(d - 1e-12 * scale, 0.0, r_max);
}
}  // namespace

double HalfSpaceBoundary::distance(const glm::dvec3& p, double r_max) const {
    return bounded(-p.y, std::abs(p.y), r_max);
}

double SlabBoundary::distance(const glm::dvec3& p, double r_max) const {
    return bounded(std::min(-p.y, p.y + thickness_), thickness_, r_max);
}

double SphereBoundary::distance(const glm::dvec3& p, double r_max) const {
    return bounded(radius_ - glm::length(p - centre_), radius_, r_max);
}

}  // namespace snowfx::media
