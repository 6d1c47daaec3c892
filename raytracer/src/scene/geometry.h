// Geometry of one frame, as the renderer consumes it: triangle meshes placed
// by transforms (optionally moving), sphere points, and prototypes with
// instances. Filled by the scene loader (mesh files, primitives) and by the
// plugin host (generator outputs). Positions are float, metres, Y up.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace snowfx {

struct VertexAttribute {
    std::string name;       // "snow_depth", "mask", "color" ...
    uint32_t components = 1;
    std::vector<float> data;  // vertex_count * components
};

struct TriangleMesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // empty or one per vertex
    std::vector<glm::vec2> uvs;      // empty or one per vertex
    std::vector<uint32_t> indices;   // 3 per triangle
    std::vector<VertexAttribute> attributes;

    size_t triangle_count() const { return indices.size() / 3; }
    const VertexAttribute* attribute(const std::string& n) const {
        for (auto& a : attributes) if (a.name == n) return &a;
        return nullptr;
    }
};

// Affine object-to-world transform. `motion` holds extra samples evenly
// spaced over the shutter (empty = static): motion[0] is at shutter open
// when non-empty and `xf` is then ignored by the renderer.
struct Placement {
    glm::mat4 xf{1.0f};
    std::vector<glm::mat4> motion;
};

struct MeshObject {
    std::string name;
    std::shared_ptr<const TriangleMesh> mesh;
    Placement placement;
    std::string material;   // name in Scene::materials
    uint32_t object_id = 0; // for the object-id AOV and masks
    bool visible = true;    // false: only an input to generators
};

struct SphereSet {
    std::string name;
    std::vector<glm::vec4> xyzr;  // world space
    std::string material;
    uint32_t object_id = 0;
};

struct Prototype {
    std::shared_ptr<const TriangleMesh> mesh;  // prototype space
    std::string material;
};

struct InstanceSet {
    std::string name;
    std::vector<Prototype> prototypes;
    std::vector<uint32_t> prototype_ids;  // per instance
    uint32_t motion_steps = 1;
    std::vector<glm::mat4> transforms;    // count * motion_steps, instance-major
    uint32_t object_id = 0;
};

// Oriented discs (Embree's oriented disc points), optionally moving: the
// cheap stand-ins of small particles (render/geometry/particle_lod.h).
struct DiscSet {
    std::string name;
    uint32_t motion_steps = 1;
    std::vector<glm::vec4> xyzr;     // count * motion_steps, disc-major: centre (world), radius
    std::vector<glm::vec3> normals;  // count * motion_steps, unit
    std::string material;
    uint32_t object_id = 0;
    size_t count() const { return motion_steps ? xyzr.size() / motion_steps : 0; }
};

// A snowfall of small particles (plugin ABI 1.1, snowfx_particle_medium_out):
// the instance set `instances` (index into FrameGeometry::instances) fills
// particle_min..max uniformly, number_density per m³, and the same snowfall
// extends over medium_min..max. Per prototype, the disc that stands for it
// (x = area at instance scale 1, yzw = unit normal in prototype space).
struct ParticleMedium {
    std::string name;
    size_t instances = 0;
    glm::vec3 particle_min{0.0f}, particle_max{0.0f}, medium_min{0.0f}, medium_max{0.0f};
    double number_density = 0;
    std::vector<glm::vec4> prototype_discs;
    float disc_pixels = 0, medium_pixels = 0;  // level-of-detail hints (0: off)
};

struct FrameGeometry {
    std::vector<MeshObject> meshes;
    std::vector<SphereSet> spheres;
    std::vector<InstanceSet> instances;
    std::vector<DiscSet> discs;
    std::vector<ParticleMedium> media;
};

// Every instance's triangles at shutter open copied into one world-space
// mesh: the reference the instanced path is compared with (tests, benches).
MeshObject flatten_instances(const InstanceSet& is, std::string name, uint32_t object_id = 1);

}  // namespace snowfx
