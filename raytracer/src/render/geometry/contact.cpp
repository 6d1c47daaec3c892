// RenderGeometry::contact: where a walk inside snow meets the opaque
// surface the snow lies on. Snow meshes share their lower boundary with the
// host (or cut slightly into it between vertices), and the walk's own
// object-only scene cannot see the host: this query finds the host in the
// hosts' scene (the top-level geometries of every object without a walk of
// its own, under the same IDs), an Embree context filter passing over the
// triangle a walk just left. Asked at every step of every walk, it used to
// traverse the top-level scene and filter the snow out hit by hit.
#include "render/geometry/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snowfx::render {
namespace {

// Embree hands the filter the context it was given: the geometry rides
// behind it.
struct ContactContext {
    RTCIntersectContext ctx;
    const RenderGeometry* geometry;
    int skip_object = -1;  // a triangle passed over (the one a walk just left), or -1
    unsigned skip_prim = 0;
};

void skip_walking_objects(const RTCFilterFunctionNArguments* args) {
    const auto* c = reinterpret_cast<const ContactContext*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] == 0) continue;
        const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
        const unsigned id = inst != RTC_INVALID_GEOMETRY_ID ? inst : RTCHitN_geomID(args->hit, args->N, i);
        if (!c->geometry->opaque_geometry(id)) args->valid[i] = 0;
        else if (c->skip_object >= 0 && c->geometry->object_of_geometry(id) == c->skip_object &&
                 RTCHitN_primID(args->hit, args->N, i) == c->skip_prim)
            args->valid[i] = 0;
    }
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision
// Detection, 2005, 5.1.5), in double: by the Voronoi region of p.
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0)) {
        // Degenerate (a sliver baked to float): its closest point is on an edge.
        glm::dvec3 best = a;
        double best2 = glm::dot(p - a, p - a);
        const glm::dvec3 ends[3][2] = {{a, b}, {b, c}, {c, a}};
        for (const auto& e : ends) {
            const glm::dvec3 u = e[1] - e[0];
            const double uu = glm::dot(u, u);
            const double s = uu > 0 ? std::clamp(glm::dot(p - e[0], u) / uu, 0.0, 1.0) : 0.0;
            const glm::dvec3 q = e[0] + s * u;
            const double q2 = glm::dot(p - q, p - q);
            if (q2 < best2) best2 = q2, best = q;
        }
        return best;
    }
    const double v = vb / denom, w = vc / denom;
    return a + v * ab + w * ac;
}

struct DistanceQuery {
    const RenderGeometry* geometry;
    glm::dvec3 p;
    double best;    // distance to the nearest primitive seen so far (exact, double)
    double slack;   // how far the float query point may be from p
};

bool nearest_host(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<DistanceQuery*>(args->userPtr);
    const int object = q->geometry->object_of_geometry(args->geomID);
    const RenderObject* o = object >= 0 ? &q->geometry->objects()[size_t(object)] : nullptr;
    double d = 0;  // unknown shape (instance, moving mesh, sphere or disc points): no ball
    if (o && args->context->instStackSize == 0 && o->kind == RenderObject::Kind::Mesh && !o->hit_triangles.empty() &&
        args->primID < o->hit_triangles.size()) {
        const HitTriangle& t = o->hit_triangles[args->primID];
        const glm::dvec3 c = closest_on_triangle(q->p, glm::dvec3(t.p0), glm::dvec3(t.p1), glm::dvec3(t.p2));
        d = glm::length(q->p - c);
    }
    if (!(d < q->best)) return false;
    q->best = d;
    // Embree culls by the float query point: the radius covers its rounding.
    args->query->radius = std::nextafter(float(d + q->slack), INFINITY);
    return true;
}

}  // namespace

double RenderGeometry::host_distance(const glm::dvec3& p, double r_max) const {
    if (!hosts_) return r_max;
    if (hosts_move_) return 0.0;
    constexpr double kRoundoff = std::numeric_limits<float>::epsilon() * 0.5;
    const double coords = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + r_max;
    DistanceQuery q{this, p, r_max, 4 * kRoundoff * coords};
    RTCPointQuery pq;
    pq.x = float(p.x), pq.y = float(p.y), pq.z = float(p.z);
    pq.time = 0;
    pq.radius = std::nextafter(float(r_max + q.slack), INFINITY);
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    rtcPointQuery(hosts_, &pq, &ctx, nearest_host, &q);
    // Less a margin for the float ray queries this bound stands in for: their
    // origins and the triangles' planes are rounded to float at these coordinates.
    return std::max(0.0, q.best - 16 * kRoundoff * coords);
}

bool RenderGeometry::contact(const Ray& ray, const SurfaceHit* skip, SurfaceHit* hit) const {
    ContactContext c;
    rtcInitIntersectContext(&c.ctx);
    c.geometry = this;
    // Without a triangle to pass over, the hosts' scene needs no filter (it holds no walking object).
    if (skip || !hosts_) c.ctx.filter = skip_walking_objects;
    if (skip) c.skip_object = skip->object, c.skip_prim = skip->prim_id;
    EmbreeHit eh;
    if (!intersect_embree(ray, &eh, &c.ctx, hosts_)) return false;
    build_hit(eh, ray, hit);
    return true;
}

}  // namespace snowfx::render
