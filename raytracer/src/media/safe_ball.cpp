#include "media/safe_ball.h"

#include <algorithm>

namespace snowfx::media {

namespace {
double distance2(const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 d = a - b;
    return glm::dot(d, d);
}
}  // namespace

BoundaryHit SafeBallBoundary::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    // The walk moves to o + t_max d when nothing is crossed: computed as it does.
    const glm::dvec3 end = o + t_max * d;
    // The first query leaves the entry point on the surface: the boundary's own (ObjectBoundary
    // treats its first query as the one from the entry).
    if (!started_) {
        started_ = true;
        ++counts_.ray_queries;
        return inner_.intersect(o, d, t_max);
    }
    // o is in the current ball (the walk's last position, or its centre): a ball is dropped as
    // soon as a step leaves it.
    if (radius2_ >= 0.0 && distance2(end, centre_) < radius2_) {
        ++counts_.skipped;
        return {};
    }
    if (wait_ > 0) {
        --wait_;
    } else {
        ++counts_.distance_queries;
        const double r = inner_.distance(o, reach_);
        if (r > 0.0 && t_max < r) {
            centre_ = o;
            radius2_ = r * r;
            backoff_ = 1;
            ++counts_.skipped;
            return {};
        }
        // Too small to hold this step: distance queries pause, longer each time.
        radius2_ = -1.0;
        wait_ = backoff_;
        backoff_ = std::min(2 * backoff_, 16);
    }
    ++counts_.ray_queries;
    return inner_.intersect(o, d, t_max);
}

double safe_ball_reach(const MediumCoefficients& m) {
    const glm::dvec3 transport = m.sigma_t * (1.0 - m.g * m.albedo);
    return 64.0 / std::min({transport.x, transport.y, transport.z});
}

}  // namespace snowfx::media
