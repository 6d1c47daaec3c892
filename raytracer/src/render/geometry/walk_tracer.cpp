// Walk tracers (subsurface.h ObjectTracer): one object alone, for the random
// walks inside it. Queries arrive in double-precision world space and are
// cast in the object's own frame, where floats resolve a walk's steps:
//   - static mesh: its walk scene holds the world vertices relative to their
//     bounding box's centre (RenderObject::local_origin), a translation;
//   - moving mesh, instance: the object-space scene, the query carried there
//     by the inverse of the placement at the walk's time, in double;
//   - sphere point (a grain): analytic, in double.
// The walk's first ray leaves the entry point: it ignores the entry's own
// triangle (a ray leaving a flat triangle cannot cross it again, so any hit
// on it is rounding: Embree's robust intersector reports one at t = -0 for a
// ray starting exactly in the triangle's plane), and starts a few float
// roundoffs inside, so that its rounded origin is inside the neighbouring
// triangles' planes too.
#include "render/geometry/embree_scene.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

namespace snowfx::render {
namespace {

constexpr double kRoundoff = std::numeric_limits<float>::epsilon() * 0.5;

// The first ray's origin: p (local frame) moved along the inward normal by
// 8 float roundoffs of its largest coordinate.
glm::dvec3 nudged_inward(const glm::dvec3& p, const glm::dvec3& inward) {
    const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return p + (8 * kRoundoff * m) * inward;
}

// The host a walk meets (RenderGeometry::contact), queried in float world
// space: finding which surface the snow lies on needs no walk-step precision.
bool host_along(const RenderGeometry& geo, const glm::dvec3& o, const glm::dvec3& d, double tmax, float time,
                const SurfaceHit* skip, SurfaceHit* hit, double* t) {
    Ray ray;
    ray.o = glm::vec3(o);
    ray.d = glm::vec3(d);
    ray.tmax = float(std::min(tmax, 1e30));
    ray.time = time;
    if (!geo.contact(ray, skip, hit)) return false;
    *t = double(hit->t);
    return true;
}

// Barycentric interpolation of triangle `prim` of positions `pos` in double.
glm::dvec3 point_on(const TriangleMesh& m, const glm::vec3* pos, uint32_t prim, glm::vec2 bary) {
    const uint32_t* i = &m.indices[3 * size_t(prim)];
    const double b1 = bary.x, b2 = bary.y, b0 = 1 - b1 - b2;
    return b0 * glm::dvec3(pos[i[0]]) + b1 * glm::dvec3(pos[i[1]]) + b2 * glm::dvec3(pos[i[2]]);
}

class LocalTracer : public ObjectTracer {
public:
    // A static mesh: its walk scene is in world space less o.local_origin.
    LocalTracer(const RenderGeometry& geo, RTCScene s, const RenderObject& o, float extent, const SurfaceHit& entry)
        : geo_(geo), scene_(s), static_(&o), mesh_(o.mesh), transformed_(false), own_grid_(o.own_grid.get()),
          host_grid_(o.host_grid.get()),
          extent_(extent), entry_(entry) {
        const glm::dvec3 origin = o.local_origin;
        glm::dvec3 corners[3];
        const HitTriangle& t = o.hit_triangles[entry.prim_id];
        corners[0] = glm::dvec3(t.p0) - origin, corners[1] = glm::dvec3(t.p1) - origin, corners[2] = glm::dvec3(t.p2) - origin;
        const double b1 = entry.bary.x, b2 = entry.bary.y;
        entry_local_ = (1 - b1 - b2) * corners[0] + b1 * corners[1] + b2 * corners[2];
        entry_world_ = entry_local_ + origin;
        first_origin_ = nudged_inward(entry_local_, -glm::dvec3(entry.ng));
    }
    // An object-space mesh placed by xf (the walk's time).
    LocalTracer(const RenderGeometry& geo, RTCScene s, const TriangleMesh& m, const glm::mat4& xf, float extent,
                const SurfaceHit& entry)
        : geo_(geo), scene_(s), mesh_(&m), transformed_(true), xf_(xf), xf_d_(glm::dmat4(xf)), inv_d_(glm::inverse(glm::dmat4(xf))),
          extent_(extent), entry_(entry) {
        entry_local_ = point_on(m, m.positions.data(), entry.prim_id, entry.bary);
        entry_world_ = glm::dvec3(xf_d_ * glm::dvec4(entry_local_, 1));
        // Normals go to object space by the transpose (the inverse of the inverse transpose).
        const glm::dvec3 n = glm::transpose(glm::dmat3(xf_d_)) * glm::dvec3(entry.ng);
        first_origin_ = nudged_inward(entry_local_, -glm::normalize(n));
    }

    glm::dvec3 entry_point() const override { return entry_world_; }

    bool intersect(const glm::dvec3& o, const glm::dvec3& d, double tmax, bool from_entry, SurfaceHit* hit,
                   double* t) const override {
        ++counts_.own_asked;
        // A segment in cells none of the object's triangles touches: no crossing.
        if (!from_entry && own_grid_ && own_grid_->segment_free(o, d, tmax)) return ++counts_.own_skipped, false;
        glm::dvec3 ol, dl = d;  // not normalised in object space: t is preserved
        if (from_entry) ol = first_origin_;
        else if (transformed_) ol = glm::dvec3(inv_d_ * glm::dvec4(o, 1));
        else ol = o - static_->local_origin;
        if (transformed_) dl = glm::dmat3(inv_d_) * d;
        RTCRayHit rh;
        float tnear = 0;
        for (int tries = 0;; ++tries) {
            if (!cast(glm::vec3(ol), glm::vec3(dl), tnear, float(std::min(tmax, 1e30)), &rh)) return false;
            if (!from_entry || rh.hit.primID != entry_.prim_id || tries == 8) break;
            // On the entry triangle: cast again beyond it (FLT_MIN: a denormal tnear would be flushed to 0).
            tnear = std::max(std::nextafter(rh.ray.tfar, INFINITY), FLT_MIN);
        }
        *hit = entry_;  // object, material, instance ... of the walked object
        if (transformed_) triangle_hit(*mesh_, rh.hit.primID, rh.hit.u, rh.hit.v, xf_, hit);
        else triangle_hit(*static_, rh.hit.primID, rh.hit.u, rh.hit.v, hit);
        hit->t = rh.ray.tfar;
        *t = double(rh.ray.tfar);
        return true;
    }
    bool contact(const glm::dvec3& o, const glm::dvec3& d, double tmax, const SurfaceHit* skip, SurfaceHit* hit,
                 double* t) const override {
        ++counts_.host_asked;
        // A segment in cells without a host: the query's answer is known.
        if (host_grid_ && host_grid_->segment_free(o, d, tmax)) return ++counts_.host_skipped, false;
        return host_along(geo_, o, d, tmax, entry_.time, skip, hit, t);
    }
    float extent() const override { return extent_; }
    bool escapes(const SurfaceHit& from, const glm::vec3& d) const override { return !geo_.occluded(spawn_ray(from, d)); }
    bool can_escape() const override { return true; }
    ~LocalTracer() override { add_walk_grid_counts(counts_); }

private:
    bool cast(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar, RTCRayHit* rh) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rh->ray.org_x = o.x; rh->ray.org_y = o.y; rh->ray.org_z = o.z;
        rh->ray.dir_x = d.x; rh->ray.dir_y = d.y; rh->ray.dir_z = d.z;
        rh->ray.tnear = tnear;
        rh->ray.tfar = tfar;
        rh->ray.time = 0;
        rh->ray.mask = 0xFFFFFFFFu;
        rh->ray.id = 0;
        rh->ray.flags = 0;
        rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &ctx, rh);
        return rh->hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }

    const RenderGeometry& geo_;
    RTCScene scene_;
    const RenderObject* static_ = nullptr;
    const TriangleMesh* mesh_;
    bool transformed_;
    const OccupancyGrid* own_grid_ = nullptr;   // static meshes: where its own triangles are not
    const OccupancyGrid* host_grid_ = nullptr;  // static meshes: where the hosts are not
    mutable GridCounts counts_;
    glm::mat4 xf_{1.0f};
    glm::dmat4 xf_d_{1.0}, inv_d_{1.0};
    float extent_;
    SurfaceHit entry_;
    glm::dvec3 entry_local_{0.0}, entry_world_{0.0}, first_origin_{0.0};
};

// A sphere point (a grain): the walk sees only its own grain, as a mesh's
// walk sees only its own mesh. The exit is the far root.
class SphereTracer : public ObjectTracer {
public:
    SphereTracer(const RenderGeometry& geo, glm::vec4 sphere, const SurfaceHit& entry)
        : geo_(geo), c_(glm::vec3(sphere)), r_(sphere.w), entry_(entry) {
        // The entry point projected onto the sphere (its float position is a rounding off it).
        const glm::dvec3 n = glm::dvec3(entry.p) - c_;
        const double len = glm::length(n);
        entry_world_ = c_ + r_ * (len > 0 ? n / len : glm::dvec3(0, 1, 0));
    }
    glm::dvec3 entry_point() const override { return entry_world_; }
    bool intersect(const glm::dvec3& o, const glm::dvec3& d, double tmax, bool, SurfaceHit* hit,
                   double* t_out) const override {
        // |o + t d - c|^2 = r^2 from inside or on the sphere: the far root (the near one, on
        // the surface, is the entry itself).
        const glm::dvec3 oc = o - c_;
        const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - r_ * r_;
        const double t = -b + std::sqrt(std::max(0.0, b * b - c));
        if (!(t > 0) || t > tmax) return false;
        *hit = entry_;
        glm::dvec3 n = oc + t * d;
        const double len = glm::length(n);
        n = len > 0 ? n / len : glm::dvec3(0, 1, 0);
        hit->p = glm::vec3(c_ + r_ * n);  // re-projected onto the sphere, as primary hits are
        hit->p_error = float(5 * kRoundoff / (1 - 5 * kRoundoff)) * (glm::abs(hit->p) + glm::vec3(float(r_)));
        hit->ng = hit->ns = glm::vec3(n);
        hit->t = float(t);
        *t_out = t;
        return true;
    }
    bool contact(const glm::dvec3& o, const glm::dvec3& d, double tmax, const SurfaceHit* skip, SurfaceHit* hit,
                 double* t) const override {
        return host_along(geo_, o, d, tmax, entry_.time, skip, hit, t);
    }
    float extent() const override { return float(2 * r_); }
    bool escapes(const SurfaceHit& from, const glm::vec3& d) const override { return !geo_.occluded(spawn_ray(from, d)); }
    bool can_escape() const override { return true; }

private:
    const RenderGeometry& geo_;
    glm::dvec3 c_;
    double r_;
    SurfaceHit entry_;
    glm::dvec3 entry_world_;
};

}  // namespace

std::unique_ptr<ObjectTracer> RenderGeometry::object_tracer(const SurfaceHit& hit) const {
    if (hit.object < 0) return nullptr;
    const RenderObject& o = objects_[hit.object];
    // A transform scales lengths by at most its largest column norm: bounds the extent without
    // touching the vertices.
    auto scaled = [](float extent, const glm::mat4& xf) {
        const float k = std::max({glm::length(glm::vec3(xf[0])), glm::length(glm::vec3(xf[1])),
                                  glm::length(glm::vec3(xf[2]))});
        return extent * k;
    };
    if (o.kind == RenderObject::Kind::Mesh && o.local) {
        if (o.motion.empty()) return std::make_unique<LocalTracer>(*this, o.local, o, o.extent, hit);
        const glm::mat4 xf = interpolate_transform(o.motion.data(), uint32_t(o.motion.size()), hit.time);
        return std::make_unique<LocalTracer>(*this, o.local, *o.mesh, xf, scaled(o.extent, xf), hit);
    }
    if (o.kind == RenderObject::Kind::Spheres) return std::make_unique<SphereTracer>(*this, o.spheres->xyzr[hit.prim_id], hit);
    if (o.kind == RenderObject::Kind::Instances) {
        const InstanceSet& is = *o.instances;
        const uint32_t steps = std::max(1u, is.motion_steps);
        const glm::mat4 xf = interpolate_transform(&is.transforms[size_t(hit.instance) * steps], steps, hit.time);
        const TriangleMesh& m = *is.prototypes[hit.prototype].mesh;
        return std::make_unique<LocalTracer>(*this, prototype_scenes_[hit.object][hit.prototype], m, xf,
                                             scaled(o.prototype_extent[hit.prototype], xf), hit);
    }
    return nullptr;
}

}  // namespace snowfx::render
