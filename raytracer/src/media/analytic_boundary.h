// Analytic media boundaries for tests and benchmarks of the random walk:
// a half-space y < 0, a slab -thickness < y < 0, and a sphere.
#pragma once

#include "media/random_walk.h"

namespace snowfx::media {

class HalfSpaceBoundary : public WalkBoundary {
public:
    BoundaryHit intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const override;
    double distance(const glm::dvec3& p, double r_max) const override;
};

class SlabBoundary : public WalkBoundary {
public:
    explicit SlabBoundary(double thickness) : thickness_(thickness) {}
    BoundaryHit intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const override;
    double distance(const glm::dvec3& p, double r_max) const override;
private:
    double thickness_;
};

class SphereBoundary : public WalkBoundary {
public:
    SphereBoundary(const glm::dvec3& centre, double radius) : centre_(centre), radius_(radius) {}
    BoundaryHit intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const override;
    double distance(const glm::dvec3& p, double r_max) const override;
private:
    glm::dvec3 centre_;
    double radius_;
};

}  // namespace snowfx::media
