// The boundary a media::random_walk sees inside a renderer object: the
// object's own tracer (subsurface.h), in double precision. The walk starts
// at the tracer's entry point; its first query leaves it (the tracer ignores
// the entry triangle); exit normals face the way the walk leaves (outward,
// whatever the winding).
//
// With the frame's materials given (`hosts`), the opaque surfaces the snow
// lies on count too (ObjectTracer::contact): a host surface before the
// object's own boundary, or coincident with it within `slack` (a cover's
// lower boundary is the host surface, or cuts slightly into it between
// vertices), is an opaque hit that reflects the walk back in with the
// host's albedo. Without it, walks left through the shared lower boundary
// into the host, and thin snow rendered darker than the bare host.
// Host queries are in float world space (the host is another object): their
// origin steps back two float roundoffs of its position, so that a walk a
// rounding away from the host still finds it (only as a surface it moves
// into), and the query after a reflection passes over the triangle it left.
// The walk carries on from a few float roundoffs of the object's own size
// inside the snow, which the object's own (local-frame) queries resolve.
#pragma once

#include "media/random_walk.h"
#include "render/materials/material.h"
#include "render/materials/subsurface.h"

#include <memory>
#include <vector>

namespace snowfx::render {

class ObjectBoundary : public media::WalkBoundary {
public:
    explicit ObjectBoundary(const ObjectTracer& tracer, const std::vector<std::unique_ptr<Material>>* hosts = nullptr);
    // Where the walk starts: the entry point on the surface.
    glm::dvec3 start() const { return tracer_.entry_point(); }
    media::BoundaryHit intersect(const glm::dvec3& o, const glm::dvec3& d, double t_max) const override;
    // The surface hit of the last crossing found (the walk's exit).
    const SurfaceHit& last_hit() const { return last_; }

private:
    // An opaque host along o + t d before the own crossing at t_own (or
    // t_max when there is none), or within slack beyond it.
    bool host_contact(const glm::dvec3& o, const glm::dvec3& d, double t_max, const SurfaceHit* own, double t_own,
                      media::BoundaryHit* b) const;

    const ObjectTracer& tracer_;
    const std::vector<std::unique_ptr<Material>>* hosts_;  // by SurfaceHit::material; nullptr: no contacts
    double slack_;                                         // coincidence tolerance, m
    double inset_;                                         // restart depth after a reflection, m
    mutable bool first_ = true;
    mutable bool reflected_ = false;                       // the last hit was a host reflection
    mutable SurfaceHit last_contact_;
    mutable SurfaceHit last_;
};

}  // namespace snowfx::render
