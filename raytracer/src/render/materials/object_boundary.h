// The boundary a media::random_walk sees inside a renderer object: the
// object's own tracer (subsurface.h), in double precision. The walk starts
// at the tracer's entry point; its first query leaves it (the tracer ignores
// the entry triangle); exit normals face the way the walk leaves (outward,
// whatever the winding).
#pragma once

#include "media/random_walk.h"
#include "render/materials/subsurface.h"

namespace snowfx::render {

class ObjectBoundary : public media::WalkBoundary {
public:
    explicit ObjectBoundary(const ObjectTracer& tracer) : tracer_(tracer) {}
    // Where the walk starts: the entry point on the surface.
    glm::dvec3 start() const { return tracer_.entry_point(); }
    media::BoundaryHit intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const override;
    // The surface hit of the last crossing found (the walk's exit).
    const SurfaceHit& last_hit() const { return last_; }

private:
    const ObjectTracer& tracer_;
    mutable bool first_ = true;
    mutable SurfaceHit last_;
};

}  // namespace snowfx::render
