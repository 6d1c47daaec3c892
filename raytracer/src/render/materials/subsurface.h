// Subsurface hook: how a material runs a random walk inside its own closed
// object (snow, ice with inclusions...). The integrator owns the path; the
// material owns what happens inside.
//
// Protocol (integrator.cpp):
//   1. At a surface hit, the material's BSDF is sampled as usual. If the
//      material has a subsurface() hook and the sampled direction wi points
//      INTO the object (dot(wi, ng_outward) < 0), the path throughput is
//      multiplied by the BSDF weight (f·|cos|/pdf: the boundary/refraction
//      term the material chose) and Subsurface::walk is called with the
//      entry hit and wi.
//   2. walk() traces its own steps with `object`, which intersects ONLY the
//      object that was entered (its own Embree scene, built with
//      RTC_SCENE_FLAG_ROBUST so walks do not leak through edges, in the
//      object's own frame), and draws all random numbers from `sampler`
//      (deterministic per pixel/sample).
//   3. It returns the exit: a hit on the object's boundary, a throughput
//      weight for the whole walk (albedo / absorption / boundary terms as the
//      material decides, already divided by the sampling pdfs), and whether
//      the walk left the object at all (absorbed or bounce-capped walks
//      return exited = false and end the path).
//   4. The integrator continues the path from the exit point as from a
//      surface vertex whose BSDF is `exit_lobe` (nullptr: Lambertian
//      transmission of albedo 1 into the outside hemisphere, as in Cycles),
//      with next-event estimation at the exit and MIS as usual. wo for the
//      exit lobe is the outward geometric normal.
// The hit normals (ng, ns) of entry and exit point OUTWARD of the object
// (the side rays come from when they enter). Units: metres.
#pragma once

#include "render/geometry/hit.h"
#include "render/sampling/sampler.h"

#include <glm/glm.hpp>

namespace snowfx::render {

class Material;

// Intersects only the object being walked, for one walk (made from its entry
// hit). Queries are in double-precision world space: a walk's steps can be
// far below a float's resolution at the object's coordinates (snow's mean
// free path is 0.3 mm; a float resolves 1 mm at 10 km), so the tracer casts
// them in the object's own frame (centred on it, or its object space), where
// floats resolve them.
class ObjectTracer {
public:
    virtual ~ObjectTracer() = default;
    // The entry hit's point, recomputed in double on the surface as the tracer holds it.
    virtual glm::dvec3 entry_point() const = 0;
    // Nearest crossing of the surface along o + t d (d unit), t in (0, tmax]:
    // false if none. from_entry: o is entry_point(), and the entry's own
    // triangle is not crossed (a ray leaving a flat triangle cannot cross it
    // again: any hit on it is a rounding error). `hit` in world space with
    // the normals the mesh gives; *t the distance.
    virtual bool intersect(const glm::dvec3& o, const glm::dvec3& d, double tmax, bool from_entry, SurfaceHit* hit,
                           double* t) const = 0;
    // The nearest opaque surface of another object along o + t d (one with
    // no walk of its own: the host the snow lies on), t in [0, tmax], passing
    // over the triangle of `skip` (nullptr: none): its hit fully built (world
    // space, material, normals as the surface has them), *t the distance;
    // false: none. Float world precision: the caller allows for it.
    virtual bool contact(const glm::dvec3& /*o*/, const glm::dvec3& /*d*/, double /*tmax*/, const SurfaceHit* /*skip*/,
                         SurfaceHit* /*hit*/, double* /*t*/) const {
        return false;
    }
    // Length scale of the object (bounding-box diagonal), for step caps.
    virtual float extent() const = 0;
    // Whether the ray the integrator would spawn from `from` along d (unit,
    // world) leaves the scene: the full frame scene's occlusion query, as a
    // shadow ray to an infinite light. false where unknown (see can_escape).
    virtual bool escapes(const SurfaceHit& /*from*/, const glm::vec3& /*d*/) const { return false; }
    virtual bool can_escape() const { return false; }
    // The path depth of the vertex the walk enters at (0: the camera ray's
    // hit); set by the integrator. Exit splitting is for deeper walks only.
    int path_depth = 0;
};

struct SubsurfaceExit {
    bool exited = false;               // false: the path ends inside
    SurfaceHit hit;                    // exit point on the boundary (normals outward)
    glm::vec3 weight{0.0f};            // throughput multiplier of the whole walk
    const Material* exit_lobe = nullptr;  // BSDF at the exit; nullptr: Lambertian transmission
    int bounces = 0;                   // scattering events, for statistics
    // Exit splitting (material_snow.cpp, docs/walk-speed.md): the radiance
    // of the infinite lights that only BSDF sampling finds (selection pmf 0),
    // averaged over split_rays directions drawn as the Lambertian exit lobe
    // draws them (cosine about ns, none below ng), each seen if its ray
    // escapes. When split_rays > 0 the integrator adds beta * split_L (beta
    // after `weight`; only if the exit vertex is within max_depth) and the
    // exit lobe's own ray, if it escapes, adds none of those lights: the
    // split replaces that one-sample estimate of the same term.
    int split_rays = 0;
    glm::vec3 split_L{0.0f};
};

class Subsurface {
public:
    virtual ~Subsurface() = default;
    // `entry`: the hit where the path entered (outward normals); `wi`: unit
    // direction the path travels inside, just after crossing the boundary.
    virtual SubsurfaceExit walk(const SurfaceHit& entry, const glm::vec3& wi, Sampler& sampler,
                                const ObjectTracer& object) const = 0;
};

}  // namespace snowfx::render
