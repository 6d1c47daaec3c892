#include "accumulation/emitter.h"
#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace snowfx::plugin::accumulation {

Emitter Emitter::box(glm::dvec3 lo, glm::dvec3 hi) {
    Emitter e;
    e.kind_ = Kind::box;
    e.lo_ = glm::min(lo, hi);
    e.hi_ = glm::max(lo, hi);
    e.centroid_ = 0.5 * (e.lo_ + e.hi_);
    return e;
}

Emitter Emitter::disc(glm::dvec3 centre, double radius) {
    Emitter e;
    e.kind_ = Kind::disc;
    e.radius_ = std::max(0.0, radius);
    e.centroid_ = centre;
    e.lo_ = centre - glm::dvec3(e.radius_, 0.0, e.radius_);
    e.hi_ = centre + glm::dvec3(e.radius_, 0.0, e.radius_);
    return e;
}

Emitter Emitter::mesh(std::vector<glm::dvec3> tri) {
    Emitter e;
    e.kind_ = Kind::mesh;
    e.lo_ = glm::dvec3(1e300);
    e.hi_ = glm::dvec3(-1e300);
    double total = 0;
    glm::dvec3 moment(0.0);
    for (size_t t = 0; t + 2 < tri.size(); t += 3) {
        const double area = 0.5 * glm::length(glm::cross(tri[t + 1] - tri[t], tri[t + 2] - tri[t]));
        total += area;
        moment += area * (tri[t] + tri[t + 1] + tri[t + 2]) / 3.0;
        e.cdf_.push_back(total);
        for (int c = 0; c < 3; ++c) {
            e.lo_ = glm::min(e.lo_, tri[t + c]);
            e.hi_ = glm::max(e.hi_, tri[t + c]);
        }
    }
    if (!(total > 0)) throw std::invalid_argument("the emitter mesh has no area");
    for (double& c : e.cdf_) c /= total;
    e.centroid_ = moment / total;
    e.triangles_ = std::move(tri);
    return e;
}

glm::dvec3 Emitter::sample(StreamRng& rng) const {
    const double u = rng.uniform(), v = rng.uniform();
    switch (kind_) {
        case Kind::box: {
            const double w = rng.uniform();
            return lo_ + (hi_ - lo_) * glm::dvec3(u, w, v);
        }
        case Kind::disc: {
            const double r = radius_ * std::sqrt(u), phi = 2.0 * common::kPi * v;
            return centroid_ + glm::dvec3(r * std::cos(phi), 0.0, r * std::sin(phi));
        }
        case Kind::mesh: {
            const double pick = rng.uniform();
            const size_t t = size_t(std::lower_bound(cdf_.begin(), cdf_.end(), pick) - cdf_.begin());
            const size_t base = 3 * std::min(t, cdf_.size() - 1);
            const double su = std::sqrt(u);  // uniform in the triangle
            return triangles_[base] * (1.0 - su) + triangles_[base + 1] * (su * (1.0 - v)) +
                   triangles_[base + 2] * (su * v);
        }
    }
    return centroid_;
}

}  // namespace snowfx::plugin::accumulation
