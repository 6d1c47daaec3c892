// The frame's geometry in Embree (one level of instancing):
//   - static meshes: triangles baked into world space in the top scene;
//   - moving meshes (Placement.motion): own scene + one instance with time steps;
//   - sphere sets: RTC_GEOMETRY_TYPE_SPHERE_POINT in the top scene;
//   - instance sets: one scene per prototype, one instance geometry each
//     (motion_steps time steps). Commit order: prototypes, instances, top.
//   - disc sets: RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT in the top scene
//     (disc_points.h).
// Walk tracers (object_tracer, walk_tracer.cpp) intersect one object alone.
// Hits are rebuilt from barycentrics with error bounds (hit.h). Normals follow
// the object's whole transform as pbrt-v4's do: vertex normals through its
// inverse transpose (baked for static meshes, at hit time otherwise), and the
// winding normal of a transform that mirrors flipped back, so that both keep
// pointing to the side they pointed to in object space. Objects whose material has a
// subsurface hook get an object-only scene for walks. All scenes are
// RTC_SCENE_FLAG_ROBUST (watertight triangle tests).
#pragma once

#include "render/geometry/hit.h"
#include "render/geometry/occupancy_grid.h"
#include "render/perf/huge_pages.h"
#include "render/materials/subsurface.h"
#include "scene/geometry.h"

#include <embree3/rtcore.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace snowfx::render {

// A static triangle's world-space corners, vertex indices and unit
// geometric normal in one 64-byte record aligned to a cache line: rebuilding
// a hit reads exactly one line instead of the index triple and three
// scattered vertices (the hit is a cache miss otherwise, Embree keeps its own
// copy of the triangles in the BVH leaves), and no cross product.
struct alignas(64) HitTriangle {
    glm::vec3 p0; uint32_t i0;
    glm::vec3 p1; uint32_t i1;
    glm::vec3 p2; uint32_t i2;
    glm::vec3 ng;  // normalize(cross(p1 - p0, p2 - p0)), negated if the placement mirrors
    float plane_error = 0;  // triangle_plane_error(p0, p1, p2)
};
static_assert(sizeof(HitTriangle) == 64, "one cache line per triangle");

struct RenderObject {
    enum class Kind { Mesh, Spheres, Instances, Discs } kind = Kind::Mesh;
    std::string name;
    const TriangleMesh* mesh = nullptr;           // Mesh
    std::vector<glm::vec3> world_positions;       // Mesh, static: baked vertices
    std::vector<glm::vec3> world_normals;         // Mesh, static: baked vertex normals (if the mesh has any)
    std::vector<HitTriangle, HugePageAllocator<HitTriangle>> hit_triangles;  // Mesh, static: per triangle, for hits
    std::vector<glm::mat4> motion;                // Mesh, moving: object->world per time step
    const SphereSet* spheres = nullptr;           // Spheres
    const InstanceSet* instances = nullptr;       // Instances
    const DiscSet* discs = nullptr;               // Discs
    std::vector<int> prototype_material;          // Instances: material per prototype
    int material = -1;                            // Mesh / Spheres / Discs
    bool walks = false;                           // a material with a subsurface walk (any prototype's)
    uint32_t object_id = 0;
    int area_light = -1;                          // emissive static mesh -> light index
    RTCScene local = nullptr;                     // Mesh (moving or subsurface): object-space scene
    glm::dvec3 local_origin{0.0};                 // Mesh, static, subsurface: where `local`'s origin is in the world
    // Bounding-box diagonal of the vertices `local` was built from (world for static meshes,
    // object space otherwise); per prototype for instances. Computed once: walks ask per entry.
    float extent = 0;
    std::vector<float> prototype_extent;
    // Mesh, static, walks (occupancy_grid.h): where its own triangles are
    // not, and where the hosts are not (null when a host is not a static mesh).
    std::shared_ptr<const OccupancyGrid> own_grid, host_grid;
};

// A closest hit as Embree reports it, before the SurfaceHit is built: lets
// the integrator cast a batch of rays first and build their hits after,
// with the records' cache misses overlapping (prefetch_hit).
struct EmbreeHit {
    float t = 0, u = 0, v = 0;
    uint32_t geom_id = RTC_INVALID_GEOMETRY_ID, prim_id = 0, inst_id = RTC_INVALID_GEOMETRY_ID;
};

class RenderGeometry {
public:
    // material_of(name, object) -> index; has_subsurface(index) -> needs a walk scene.
    RenderGeometry(const FrameGeometry& g, const std::function<int(const std::string&, const std::string&)>& material_of,
                   const std::function<bool(int)>& has_subsurface);
    ~RenderGeometry();
    RenderGeometry(const RenderGeometry&) = delete;
    RenderGeometry& operator=(const RenderGeometry&) = delete;

    bool intersect(const Ray& ray, SurfaceHit* hit) const;
    bool occluded(const Ray& ray) const;
    // occluded() of up to kPacket coherent rays (shadow rays of a 4×4 pixel
    // block's first hits towards the sun) as one Embree packet.
    void occluded_packet(const Ray* rays, const bool* active, bool* occluded) const;
    // Closest hits of up to kPacket coherent rays (camera rays of a 4×4 pixel
    // block) as one Embree packet: the same hits intersect() finds, at a
    // fraction of the traversal cost. Lanes with active[k] false are skipped;
    // found[k] tells whether hits[k] was filled.
    static constexpr int kPacket = 16;
    void intersect_packet(const Ray* rays, const bool* active, SurfaceHit* hits, bool* found) const;
    // The two halves of intersect(): the closest hit (false: none), then the
    // SurfaceHit built from it (every field set).
    // `ctx` (optional) carries a filter, e.g. contact()'s skipped triangle;
    // `scene` (optional): another scene of the same geometry IDs (hosts_).
    bool intersect_embree(const Ray& ray, EmbreeHit* eh, RTCIntersectContext* ctx = nullptr,
                          RTCScene scene = nullptr) const;
    void build_hit(const EmbreeHit& eh, const Ray& ray, SurfaceHit* hit) const;
    // The same halves for a packet: found[k] tells whether eh[k] holds a hit.
    void intersect_packet_embree(const Ray* rays, const bool* active, EmbreeHit* eh, bool* found) const;
    // Starts loading the memory build_hit will read for eh (a static mesh's
    // HitTriangle record: a cache and TLB miss, 871k records are 56 MB), so
    // that the misses of a batch of hits overlap.
    void prefetch_hit(const EmbreeHit& eh) const {
        const GeomRef& ref = top_refs_[eh.inst_id != RTC_INVALID_GEOMETRY_ID ? eh.inst_id : eh.geom_id];
        const RenderObject& o = objects_[size_t(ref.object)];
        if (!o.hit_triangles.empty()) __builtin_prefetch(&o.hit_triangles[eh.prim_id]);
    }
    const std::vector<RenderObject>& objects() const { return objects_; }
    std::vector<RenderObject>& objects() { return objects_; }
    // Tracer for walks inside the object of `hit` (nullptr if it has none).
    std::unique_ptr<ObjectTracer> object_tracer(const SurfaceHit& hit) const;
    // The nearest surface along `ray` of an object without a walk of its
    // own (an opaque host a snow walk meets), its hit built (contact.cpp);
    // `skip` (or nullptr): a hit whose triangle (object, prim_id) is passed over.
    bool contact(const Ray& ray, const SurfaceHit* skip, SurfaceHit* hit) const;
    // The object of top-level geometry `id`.
    int object_of_geometry(unsigned id) const { return id < top_refs_.size() ? top_refs_[id].object : -1; }
    // Whether the top-level geometry `id` belongs to such an object.
    bool opaque_geometry(unsigned id) const { return id < opaque_ref_.size() && opaque_ref_[id]; }
    RTCScene scene() const { return top_; }
    RTCDevice device() const { return device_; }
    size_t triangle_count() const { return triangles_; }

private:
    // The occupancy grids of every static walking mesh (occupancy_grid.cpp).
    void build_walk_grids();
    struct GeomRef { int object; uint32_t instance; uint32_t prototype; };

    RTCDevice device_ = nullptr;
    RTCScene top_ = nullptr;
    // The top-level geometries of the objects without walks, under their
    // top-level IDs (the same RTCGeometry attached twice): the hosts a walk
    // meets, without the snow it walks in (contact.cpp). Null when no object walks.
    RTCScene hosts_ = nullptr;
    std::vector<RTCScene> owned_scenes_;
    std::vector<RenderObject> objects_;
    std::vector<GeomRef> top_refs_;                       // by top-level geomID
    std::vector<uint8_t> opaque_ref_;                     // by top-level geomID: its object has no walk
    std::vector<std::vector<RTCScene>> prototype_scenes_; // per object (Instances)
    size_t triangles_ = 0;
};

// Interpolated object->world matrix at time t over evenly spaced steps (as Embree does).
glm::mat4 interpolate_transform(const glm::mat4* steps, uint32_t count, float t);

// How far Embree's plane of the triangle may pass from the exact one at a
// point of it (an error bound every hit on it adds to p_error).
float triangle_plane_error(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2);

// Fills p/p_error/ng/ns/uv of a hit on the object-space mesh placed by xf (object->world).
void triangle_hit(const TriangleMesh& mesh, uint32_t prim, float u, float v, const glm::mat4& xf, SurfaceHit* hit);
// The same on a static mesh (world space: its packed triangles and baked normals).
void triangle_hit(const RenderObject& static_mesh, uint32_t prim, float u, float v, SurfaceHit* hit);

}  // namespace snowfx::render
