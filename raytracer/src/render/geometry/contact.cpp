// RenderGeometry::contact: where a walk inside snow meets the opaque
// surface the snow lies on. Snow meshes share their lower boundary with the
// host (or cut slightly into it between vertices), and the walk's own
// object-only scene cannot see the host: this query finds the host in the
// hosts' scene (the top-level geometries of every object without a walk of
// its own, under the same IDs), an Embree context filter passing over the
// triangle a walk just left. Asked at every step of every walk, it used to
// traverse the top-level scene and filter the snow out hit by hit.
#include "render/geometry/embree_scene.h"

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

}  // namespace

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
