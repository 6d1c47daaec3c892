// Where the falling snow is born.
//
// A box (the sky over the grid, a point, a horizontal rectangle), a
// horizontal disc, or the surface of a mesh; births are uniform over it
// (area-uniform on a mesh). The first particles (born at step 0) are spread
// along the fall below the emitter, as if the snow had been falling for a
// while, so a pour or a snowfall starts at its steady rate instead of with a
// burst: such a particle starts at a uniform height between `prewarm_y0` and
// its birth point, moved downwind by the mean wind over the fall so far.
#pragma once

#include "accumulation/random.h"

#include <glm/glm.hpp>
#include <vector>

namespace snowfx::plugin::accumulation {

class Emitter {
public:
    // Uniform in the box [lo, hi] (a point when lo = hi, a rectangle when lo.y = hi.y).
    static Emitter box(glm::dvec3 lo, glm::dvec3 hi);
    // Uniform over the horizontal disc of `radius` around `centre`.
    static Emitter disc(glm::dvec3 centre, double radius);
    // Area-uniform over triangles (3 vertices each, world space); throws
    // std::invalid_argument when they have no area.
    static Emitter mesh(std::vector<glm::dvec3> triangles);

    glm::dvec3 sample(StreamRng& rng) const;
    glm::dvec3 lo() const { return lo_; }  // bounds of the birth points
    glm::dvec3 hi() const { return hi_; }
    glm::dvec3 centroid() const { return centroid_; }  // mean birth point

private:
    enum class Kind { box, disc, mesh } kind_ = Kind::box;
    glm::dvec3 lo_{0.0}, hi_{0.0}, centroid_{0.0};
    double radius_ = 0;
    std::vector<glm::dvec3> triangles_;
    std::vector<double> cdf_;  // cumulative triangle areas, normalised
};

}  // namespace snowfx::plugin::accumulation
