#include "render/geometry/embree_scene.h"

#include "render/geometry/disc_points.h"
#include "snowfx/common/constants.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace snowfx::render {
namespace {

float bbox_diagonal(const glm::vec3* p, size_t n) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (size_t i = 0; i < n; ++i) {
        lo = glm::min(lo, p[i]);
        hi = glm::max(hi, p[i]);
    }
    return n ? glm::length(hi - lo) : 0.0f;
}

constexpr float kMachEps = std::numeric_limits<float>::epsilon() * 0.5f;
constexpr float gamma(int n) { return (n * kMachEps) / (1 - n * kMachEps); }

void check(RTCDevice d, const std::string& what) {
    const RTCError e = rtcGetDeviceError(d);
    if (e != RTC_ERROR_NONE) throw std::runtime_error("Embree error " + std::to_string(int(e)) + " while " + what);
}

RTCGeometry make_triangles(RTCDevice dev, const TriangleMesh& m, const glm::vec3* pos) {
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    // New buffers: Embree allocates them with the padding its SIMD loads need.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    for (size_t i = 0; i < m.positions.size(); ++i) {
        v[3 * i] = pos[i].x;
        v[3 * i + 1] = pos[i].y;
        v[3 * i + 2] = pos[i].z;
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(uint32_t), m.triangle_count()));
    std::copy(m.indices.begin(), m.indices.begin() + 3 * m.triangle_count(), idx);
    rtcCommitGeometry(g);
    return g;
}

void validate_mesh(const TriangleMesh& m, const std::string& name) {
    const size_t nv = m.positions.size();
    for (uint32_t i : m.indices)
        if (i >= nv) throw std::runtime_error("mesh '" + name + "': vertex index " + std::to_string(i) + " out of range");
    if (!m.normals.empty() && m.normals.size() != nv)
        throw std::runtime_error("mesh '" + name + "': normals count differs from vertex count");
    if (!m.uvs.empty() && m.uvs.size() != nv)
        throw std::runtime_error("mesh '" + name + "': uv count differs from vertex count");
}

// Every scene is RTC_SCENE_FLAG_ROBUST: Embree's fast triangle test is not
// watertight, and 10 km from the origin rays spawned inside a closed mesh
// leaked out through the cracks between its triangles (SpawnedRays). Every
// scene also admits a context filter: a walk's host query (contact.cpp)
// filters hits in the instanced scenes it traverses too (Embree asserts the
// flag in each); rays without a filter pay nothing for it.
RTCScene new_robust_scene(RTCDevice dev) {
    RTCScene s = rtcNewScene(dev);
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    return s;
}

RTCScene mesh_scene(RTCDevice dev, const TriangleMesh& m, const glm::vec3* pos) {
    RTCScene s = new_robust_scene(dev);
    RTCGeometry g = make_triangles(dev, m, pos);
    rtcAttachGeometryByID(s, g, 0);
    rtcReleaseGeometry(g);
    rtcCommitScene(s);
    return s;
}

void set_instance_transforms(RTCGeometry inst, const glm::mat4* steps, uint32_t count) {
    rtcSetGeometryTimeStepCount(inst, count);
    for (uint32_t s = 0; s < count; ++s)
        rtcSetGeometryTransform(inst, s, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &steps[s][0][0]);
}

glm::vec3 transform_point_error(const glm::mat4& m, const glm::vec3& p, const glm::vec3& e, glm::vec3* err) {
    // pbrt-v4 Transform::operator()(Point3fi): error of the product plus propagated error.
    glm::vec3 out;
    for (int r = 0; r < 3; ++r) {
        out[r] = m[0][r] * p.x + m[1][r] * p.y + m[2][r] * p.z + m[3][r];
        const float abs_sum = std::abs(m[0][r] * p.x) + std::abs(m[1][r] * p.y) + std::abs(m[2][r] * p.z) +
                              std::abs(m[3][r]);
        const float prop = std::abs(m[0][r]) * e.x + std::abs(m[1][r]) * e.y + std::abs(m[2][r]) * e.z;
        (*err)[r] = gamma(3) * abs_sum + (gamma(3) + 1) * prop;
    }
    return out;
}

}  // namespace

glm::mat4 interpolate_transform(const glm::mat4* steps, uint32_t count, float t) {
    if (count <= 1) return steps[0];
    const float f = std::clamp(t, 0.0f, 1.0f) * float(count - 1);
    const uint32_t i = std::min(uint32_t(f), count - 2);
    const float w = f - float(i);
    return steps[i] * (1 - w) + steps[i + 1] * w;
}

// pbrt's bound of a hit point (below) is enough for pbrt's own intersector,
// which rejects hits closer than its rounding; Embree's does not, and its
// plane of a triangle (float edges, their float cross product) and the ray
// origin's float difference to a corner each round by a few roundoffs of the
// triangle's size, more for slivers, whose normal is ill-conditioned: 5
// roundoffs of the longest edge times (1 + 1 / sin of the smallest angle)
// (the two longest edges' product over twice the area), with margin. A
// triangle near the origin but larger than its coordinates (a sphere's
// facets around its point at x = 0) needs this more than pbrt's term.
float triangle_plane_error(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
    const float a = glm::length(p1 - p0), b = glm::length(p2 - p1), c = glm::length(p0 - p2);
    const float twice_area = glm::length(glm::cross(p1 - p0, p2 - p0));
    const float longest = std::max({a, b, c}), second = a + b + c - longest - std::min({a, b, c});
    const float ill = twice_area > longest * second * 1e-6f ? longest * second / twice_area : 1e6f;
    return gamma(8) * longest * (1 + ill);
}

namespace {

glm::vec3 triangle_normal(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

// One triangle as the hit needs it: its vertex indices (for normals and
// uvs), its corners, and what is known of its plane.
struct TriangleCorners {
    uint32_t i0, i1, i2;
    glm::vec3 p0, p1, p2;
    const glm::vec3* normals;  // per-vertex normals in the corners' space; null: none
    const glm::vec3* unit_ng;  // oriented unit normal when the corners are world space (HitTriangle::ng)
    float plane_error;         // triangle_plane_error of the corners (in their space)
};

// Hit on triangle `prim` at barycentrics (u, v). xf null: the corners are
// world space and c.unit_ng is their normal. Otherwise they are object space
// placed by *xf, and the normals go through its inverse transpose, which
// keeps the object-space side of both the winding and the vertex normals.
void triangle_hit_at(const TriangleMesh& m, const TriangleCorners& c, uint32_t prim, float u, float v,
                     const glm::mat4* xf, SurfaceHit* h) {
    const uint32_t i0 = c.i0, i1 = c.i1, i2 = c.i2;
    const glm::vec3 &p0 = c.p0, &p1 = c.p1, &p2 = c.p2;
    const glm::vec3* normals = c.normals;
    const float plane_error = c.plane_error;
    const float b0 = 1 - u - v;
    glm::vec3 p = b0 * p0 + u * p1 + v * p2;
    glm::vec3 err = gamma(7) * (glm::abs(b0 * p0) + glm::abs(u * p1) + glm::abs(v * p2)) + plane_error;
    glm::vec3 ng = xf ? glm::cross(p1 - p0, p2 - p0) : *c.unit_ng;
    glm::vec3 ns = normals ? b0 * normals[i0] + u * normals[i1] + v * normals[i2] : ng;
    if (xf) {
        glm::vec3 e2;
        p = transform_point_error(*xf, p, err, &e2);
        err = e2;
        const glm::mat3 nt = glm::transpose(glm::inverse(glm::mat3(*xf)));
        ng = glm::normalize(nt * ng);
        ns = nt * ns;
    }
    if (normals && glm::dot(ns, ns) > 0) {
        ns = glm::normalize(ns);
        if (glm::dot(ng, ns) < 0) ng = -ng;  // vertex normals define the outside
    } else {
        ns = ng;
    }
    h->p = p;
    h->p_error = err;
    h->ng = ng;
    h->ns = ns;
    h->uv = m.uvs.empty() ? glm::vec2(u, v) : b0 * m.uvs[i0] + u * m.uvs[i1] + v * m.uvs[i2];
    h->prim_id = prim;
    h->mesh = &m;
    h->bary = {u, v};
}

}  // namespace

void triangle_hit(const TriangleMesh& m, uint32_t prim, float u, float v, const glm::mat4& xf, SurfaceHit* h) {
    const uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    const glm::vec3* pos = m.positions.data();
    const TriangleCorners c{i0, i1, i2, pos[i0], pos[i1], pos[i2], m.normals.empty() ? nullptr : m.normals.data(),
                            nullptr, triangle_plane_error(pos[i0], pos[i1], pos[i2])};
    triangle_hit_at(m, c, prim, u, v, &xf, h);
}

// triangle_hit_at's case of a static mesh without vertex normals or uvs
// (the dragon, a ground), read straight from the record: without the
// corners copied to a TriangleCorners on the stack and read back, and the
// branches for normals, uvs and transforms, a render takes 1.8-2.0 % less
// time (bench_render --ab, docs/ray-rate.md). Its roundings are those GCC
// gives triangle_hit_at (the products rounded, since their absolute values
// reuse them; the bound's last product-sum fused), spelled out with
// contraction off so the compiler cannot choose others: images did not
// change by a bit.
namespace {

__attribute__((optimize("fp-contract=off"))) void flat_triangle_hit(const HitTriangle& t, float u, float v,
                                                                     SurfaceHit* h) {
    const float b0 = 1 - u - v;
    const glm::vec3 q0 = b0 * t.p0, q1 = u * t.p1, q2 = v * t.p2;
    h->p = q0 + q1 + q2;
    const glm::vec3 s = glm::abs(q0) + glm::abs(q1) + glm::abs(q2);
    const float g = gamma(7);
    h->p_error = {std::fma(g, s.x, t.plane_error), std::fma(g, s.y, t.plane_error), std::fma(g, s.z, t.plane_error)};
}

}  // namespace

void triangle_hit(const RenderObject& o, uint32_t prim, float u, float v, SurfaceHit* h) {
    const HitTriangle& t = o.hit_triangles[prim];
    if (o.world_normals.empty() && o.mesh->uvs.empty()) {
        flat_triangle_hit(t, u, v, h);
        h->ng = t.ng;
        h->ns = t.ng;
        h->uv = glm::vec2(u, v);
        h->prim_id = prim;
        h->mesh = o.mesh;
        h->bary = {u, v};
        return;
    }
    const TriangleCorners c{t.i0, t.i1, t.i2, t.p0, t.p1, t.p2,
                            o.world_normals.empty() ? nullptr : o.world_normals.data(), &t.ng, t.plane_error};
    triangle_hit_at(*o.mesh, c, prim, u, v, nullptr, h);
}

RenderGeometry::RenderGeometry(const FrameGeometry& g,
                               const std::function<int(const std::string&, const std::string&)>& material_of,
                               const std::function<bool(int)>& has_subsurface) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("cannot create the Embree device");
    top_ = new_robust_scene(device_);
    auto attach_top = [&](RTCGeometry geom, GeomRef ref) {
        const unsigned id = rtcAttachGeometry(top_, geom);
        rtcReleaseGeometry(geom);
        if (top_refs_.size() <= id) top_refs_.resize(id + 1);
        top_refs_[id] = ref;
    };

    for (const MeshObject& mo : g.meshes) {
        if (!mo.visible || !mo.mesh || mo.mesh->triangle_count() == 0) continue;
        validate_mesh(*mo.mesh, mo.name);
        RenderObject o;
        o.kind = RenderObject::Kind::Mesh;
        o.name = mo.name;
        o.mesh = mo.mesh.get();
        o.material = material_of(mo.material, mo.name);
        o.object_id = mo.object_id;
        const int index = int(objects_.size());
        triangles_ += mo.mesh->triangle_count();
        const bool walk = has_subsurface(o.material);
        o.walks = walk;
        if (mo.placement.motion.empty()) {
            o.world_positions.resize(mo.mesh->positions.size());
            for (size_t i = 0; i < o.world_positions.size(); ++i)
                o.world_positions[i] = glm::vec3(mo.placement.xf * glm::vec4(mo.mesh->positions[i], 1));
            attach_top(make_triangles(device_, *o.mesh, o.world_positions.data()), {index, 0, 0});
            // A mirroring placement reverses the winding: its normal is flipped back.
            const glm::mat3 linear(mo.placement.xf);
            const float orientation = glm::determinant(linear) < 0 ? -1.0f : 1.0f;
            o.hit_triangles.resize(mo.mesh->triangle_count());
            for (size_t t = 0; t < o.hit_triangles.size(); ++t) {
                const uint32_t* i = &mo.mesh->indices[3 * t];
                const auto& w = o.world_positions;
                o.hit_triangles[t] = {w[i[0]], i[0], w[i[1]], i[1], w[i[2]], i[2],
                                      orientation * triangle_normal(w[i[0]], w[i[1]], w[i[2]]),
                                      triangle_plane_error(w[i[0]], w[i[1]], w[i[2]])};
            }
            if (!mo.mesh->normals.empty()) {
                const glm::mat3 nt = glm::transpose(glm::inverse(linear));
                o.world_normals.resize(mo.mesh->normals.size());
                for (size_t i = 0; i < o.world_normals.size(); ++i) {
                    const glm::vec3 n = nt * mo.mesh->normals[i];
                    o.world_normals[i] = glm::dot(n, n) > 0 ? glm::normalize(n) : n;  // zero stays zero: no normal
                }
            }
            if (walk) {
                // The walk scene holds the vertices relative to the bounding box's centre, where
                // floats resolve the walk's steps whatever the object's world coordinates.
                glm::vec3 lo(1e30f), hi(-1e30f);
                for (const glm::vec3& w : o.world_positions) lo = glm::min(lo, w), hi = glm::max(hi, w);
                o.extent = glm::length(hi - lo);
                o.local_origin = glm::dvec3(0.5f * (lo + hi));
                std::vector<glm::vec3> local(o.world_positions.size());
                for (size_t i = 0; i < local.size(); ++i) local[i] = glm::vec3(glm::dvec3(o.world_positions[i]) - o.local_origin);
                o.local = mesh_scene(device_, *o.mesh, local.data());
                owned_scenes_.push_back(o.local);
            }
        } else {
            o.motion = mo.placement.motion;
            o.extent = bbox_diagonal(o.mesh->positions.data(), o.mesh->positions.size());
            o.local = mesh_scene(device_, *o.mesh, o.mesh->positions.data());
            owned_scenes_.push_back(o.local);
            RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(inst, o.local);
            set_instance_transforms(inst, o.motion.data(), uint32_t(o.motion.size()));
            rtcCommitGeometry(inst);
            attach_top(inst, {index, 0, 0});
        }
        objects_.push_back(std::move(o));
    }

    for (const SphereSet& ss : g.spheres) {
        if (ss.xyzr.empty()) continue;
        RenderObject o;
        o.kind = RenderObject::Kind::Spheres;
        o.name = ss.name;
        o.spheres = &ss;
        o.material = material_of(ss.material, ss.name);
        o.object_id = ss.object_id;
        o.walks = has_subsurface(o.material);
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto* b = static_cast<glm::vec4*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                                  sizeof(glm::vec4), ss.xyzr.size()));
        std::copy(ss.xyzr.begin(), ss.xyzr.end(), b);
        rtcCommitGeometry(geom);
        attach_top(geom, {int(objects_.size()), 0, 0});
        objects_.push_back(std::move(o));
    }

    for (const DiscSet& ds : g.discs) {
        if (ds.count() == 0) continue;
        RenderObject o;
        o.kind = RenderObject::Kind::Discs;
        o.name = ds.name;
        o.discs = &ds;
        o.material = material_of(ds.material, ds.name);
        o.object_id = ds.object_id;
        attach_top(make_disc_points(device_, ds), {int(objects_.size()), 0, 0});
        objects_.push_back(std::move(o));
    }

    for (const InstanceSet& is : g.instances) {
        const uint32_t steps = std::max(1u, is.motion_steps);
        if (is.transforms.size() != is.prototype_ids.size() * steps)
            throw std::runtime_error("instance set '" + is.name + "': expected " +
                                     std::to_string(is.prototype_ids.size() * steps) + " transforms, got " +
                                     std::to_string(is.transforms.size()));
        RenderObject o;
        o.kind = RenderObject::Kind::Instances;
        o.name = is.name;
        o.instances = &is;
        o.object_id = is.object_id;
        const int index = int(objects_.size());
        std::vector<RTCScene> protos;
        for (const Prototype& p : is.prototypes) {
            if (!p.mesh) throw std::runtime_error("instance set '" + is.name + "': prototype without a mesh");
            validate_mesh(*p.mesh, is.name);
            const int mat = material_of(p.material, is.name);
            o.prototype_material.push_back(mat);
            o.walks = o.walks || has_subsurface(mat);
            o.prototype_extent.push_back(bbox_diagonal(p.mesh->positions.data(), p.mesh->positions.size()));
            RTCScene s = mesh_scene(device_, *p.mesh, p.mesh->positions.data());
            owned_scenes_.push_back(s);
            protos.push_back(s);
        }
        for (size_t i = 0; i < is.prototype_ids.size(); ++i) {
            const uint32_t pid = is.prototype_ids[i];
            if (pid >= protos.size())
                throw std::runtime_error("instance set '" + is.name + "': prototype id " + std::to_string(pid) +
                                         " out of range");
            triangles_ += is.prototypes[pid].mesh->triangle_count();
            RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(inst, protos[pid]);
            set_instance_transforms(inst, &is.transforms[i * steps], steps);
            rtcCommitGeometry(inst);
            attach_top(inst, {index, uint32_t(i), pid});
        }
        prototype_scenes_.resize(objects_.size() + 1);
        prototype_scenes_[index] = protos;
        objects_.push_back(std::move(o));
    }
    prototype_scenes_.resize(objects_.size());
    // Walks look for the opaque surfaces their snow lies on (contact.cpp).
    // opaque_ref_ marks them: the hosts' scene below is built from it, and a
    // context filter uses it only where that scene cannot serve (a query that
    // skips a triangle, or a frame with no hosts' scene).
    opaque_ref_.resize(top_refs_.size());
    bool any_walk = false;
    for (size_t i = 0; i < top_refs_.size(); ++i) {
        opaque_ref_[i] = !objects_[size_t(top_refs_[i].object)].walks;
        any_walk = any_walk || !opaque_ref_[i];
    }
    if (any_walk) {
        // Walks ask for hosts at every step: a scene of the hosts alone spares
        // those queries the traversal of the snow they start in (and a filter
        // call per snow triangle within reach).
        hosts_ = new_robust_scene(device_);
        for (size_t i = 0; i < top_refs_.size(); ++i)
            if (opaque_ref_[i]) rtcAttachGeometryByID(hosts_, rtcGetGeometry(top_, unsigned(i)), unsigned(i));
        rtcCommitScene(hosts_);
        if (walk_grids_enabled()) build_walk_grids();
    }
    rtcCommitScene(top_);
    check(device_, "building the scene");
}

RenderGeometry::~RenderGeometry() {
    for (RTCScene s : owned_scenes_) rtcReleaseScene(s);
    if (hosts_) rtcReleaseScene(hosts_);
    if (top_) rtcReleaseScene(top_);
    if (device_) rtcReleaseDevice(device_);
}

void RenderGeometry::build_hit(const EmbreeHit& rh, const Ray& ray, SurfaceHit* h) const {
    const bool via_instance = rh.inst_id != RTC_INVALID_GEOMETRY_ID;
    const GeomRef& ref = top_refs_[via_instance ? rh.inst_id : rh.geom_id];
    const RenderObject& o = objects_[ref.object];
    h->t = rh.t;
    h->time = ray.time;
    h->object = ref.object;
    h->object_id = o.object_id;
    h->instance = 0;  // every field is set: a reused SurfaceHit keeps nothing stale
    h->prototype = 0;
    h->footprint = 0;  // the integrator sets it for camera-cone hits
    switch (o.kind) {
    case RenderObject::Kind::Mesh:
        h->material = o.material;
        if (o.motion.empty()) {
            triangle_hit(o, rh.prim_id, rh.u, rh.v, h);
        } else {
            const glm::mat4 xf = interpolate_transform(o.motion.data(), uint32_t(o.motion.size()), ray.time);
            triangle_hit(*o.mesh, rh.prim_id, rh.u, rh.v, xf, h);
        }
        break;
    case RenderObject::Kind::Instances: {
        const InstanceSet& is = *o.instances;
        const uint32_t steps = std::max(1u, is.motion_steps);
        const glm::mat4 xf = interpolate_transform(&is.transforms[size_t(ref.instance) * steps], steps, ray.time);
        const TriangleMesh& m = *is.prototypes[ref.prototype].mesh;
        h->material = o.prototype_material[ref.prototype];
        triangle_hit(m, rh.prim_id, rh.u, rh.v, xf, h);
        h->prim_id = rh.prim_id;
        h->instance = ref.instance;
        h->prototype = ref.prototype;
        break;
    }
    case RenderObject::Kind::Discs:
        disc_hit(*o.discs, rh.prim_id, ray, rh.t, h);
        h->material = o.material;
        break;
    case RenderObject::Kind::Spheres: {
        const glm::vec4 s = o.spheres->xyzr[rh.prim_id];
        const glm::vec3 c(s);
        const glm::vec3 ph = ray.o + ray.d * rh.t;
        glm::vec3 n = ph - c;
        const float len = glm::length(n);
        n = len > 0 ? n / len : glm::vec3(0, 1, 0);
        h->p = c + s.w * n;  // re-projected onto the sphere (pbrt)
        h->p_error = gamma(5) * (glm::abs(h->p) + glm::vec3(std::abs(s.w)));
        h->ng = h->ns = n;
        h->uv = {std::atan2(n.x, n.z) / (2 * common::kPiF) + 0.5f, std::acos(std::clamp(n.y, -1.0f, 1.0f)) / common::kPiF};
        h->prim_id = rh.prim_id;
        h->mesh = nullptr;
        h->bary = glm::vec2(0.0f);
        h->material = o.material;
        break;
    }
    }
}

bool RenderGeometry::intersect_embree(const Ray& ray, EmbreeHit* eh, RTCIntersectContext* ctx, RTCScene scene) const {
    RTCIntersectContext plain;
    if (!ctx) {
        rtcInitIntersectContext(&plain);
        ctx = &plain;
    }
    RTCRayHit rh;
    rh.ray.org_x = ray.o.x; rh.ray.org_y = ray.o.y; rh.ray.org_z = ray.o.z;
    rh.ray.dir_x = ray.d.x; rh.ray.dir_y = ray.d.y; rh.ray.dir_z = ray.d.z;
    rh.ray.tnear = 0;
    rh.ray.tfar = ray.tmax;
    rh.ray.time = ray.time;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene ? scene : top_, ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    eh->t = rh.ray.tfar;
    eh->u = rh.hit.u;
    eh->v = rh.hit.v;
    eh->geom_id = rh.hit.geomID;
    eh->prim_id = rh.hit.primID;
    eh->inst_id = rh.hit.instID[0];
    return true;
}

bool RenderGeometry::intersect(const Ray& ray, SurfaceHit* hit) const {
    EmbreeHit eh;
    if (!intersect_embree(ray, &eh)) return false;
    build_hit(eh, ray, hit);
    return true;
}

namespace {

// The 16 lanes of an Embree packet from our rays; valid[k] = -1 for the
// active lanes, 0 for the others (Embree skips those).
void fill_ray16(const Ray* rays, const bool* active, int* valid, RTCRay16& r) {
    for (int k = 0; k < 16; ++k) {
        const Ray& ray = rays[k];
        valid[k] = active[k] ? -1 : 0;
        r.org_x[k] = ray.o.x; r.org_y[k] = ray.o.y; r.org_z[k] = ray.o.z;
        r.dir_x[k] = ray.d.x; r.dir_y[k] = ray.d.y; r.dir_z[k] = ray.d.z;
        r.tnear[k] = 0;
        r.tfar[k] = ray.tmax;
        r.time[k] = ray.time;
        r.mask[k] = 0xFFFFFFFFu;
        r.id[k] = 0;
        r.flags[k] = 0;
    }
}

// Context for a packet of coherent rays (a pixel block's camera rays, their
// sun shadow rays).
RTCIntersectContext coherent_context() {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    return ctx;
}

}  // namespace

void RenderGeometry::intersect_packet_embree(const Ray* rays, const bool* active, EmbreeHit* eh, bool* found) const {
    static_assert(kPacket == 16, "rtcIntersect16");
    RTCIntersectContext ctx = coherent_context();
    alignas(64) int valid[16];
    RTCRayHit16 rh;
    fill_ray16(rays, active, valid, rh.ray);
    for (int k = 0; k < 16; ++k) {
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, top_, &ctx, &rh);
    for (int k = 0; k < 16; ++k) {
        found[k] = active[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        if (!found[k]) continue;
        eh[k].t = rh.ray.tfar[k];
        eh[k].u = rh.hit.u[k];
        eh[k].v = rh.hit.v[k];
        eh[k].geom_id = rh.hit.geomID[k];
        eh[k].prim_id = rh.hit.primID[k];
        eh[k].inst_id = rh.hit.instID[0][k];
    }
}

void RenderGeometry::intersect_packet(const Ray* rays, const bool* active, SurfaceHit* hits, bool* found) const {
    EmbreeHit eh[kPacket];
    intersect_packet_embree(rays, active, eh, found);
    for (int k = 0; k < kPacket; ++k) {
        if (!found[k]) continue;
        build_hit(eh[k], rays[k], &hits[k]);
    }
}

bool RenderGeometry::occluded(const Ray& ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    r.org_x = ray.o.x; r.org_y = ray.o.y; r.org_z = ray.o.z;
    r.dir_x = ray.d.x; r.dir_y = ray.d.y; r.dir_z = ray.d.z;
    r.tnear = 0;
    r.tfar = ray.tmax;
    r.time = ray.time;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
    rtcOccluded1(top_, &ctx, &r);
    return r.tfar < 0;
}

void RenderGeometry::occluded_packet(const Ray* rays, const bool* active, bool* occluded) const {
    static_assert(kPacket == 16, "rtcOccluded16");
    RTCIntersectContext ctx = coherent_context();
    alignas(64) int valid[16];
    RTCRay16 r;
    fill_ray16(rays, active, valid, r);
    rtcOccluded16(valid, top_, &ctx, &r);
    for (int k = 0; k < 16; ++k) occluded[k] = active[k] && r.tfar[k] < 0;
}

}  // namespace snowfx::render
