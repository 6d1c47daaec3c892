// Embree ray queries over triangle meshes (world space). Queries are const
// and thread-safe once committed; results do not depend on the BVH build,
// so they are identical whatever the thread count.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <memory>
#include <vector>

namespace snowfx::plugin::core {

struct RayHit {
    bool hit = false;
    float t = 0;
    uint32_t geometry = 0;   // index in add order
    uint32_t triangle = 0;
    float u = 0, v = 0;      // barycentrics of vertices 1 and 2
    glm::vec3 geometric_normal{0};  // unnormalised, Embree's convention
};

class RayScene {
public:
    RayScene();
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    // Copies the arrays; returns the geometry index. Call before commit().
    uint32_t add_mesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);
    void commit();

    bool occluded(const glm::vec3& origin, const glm::vec3& dir, float tnear, float tfar) const;
    // Occlusion of n rays from one origin (a fan: directions dirs[0..n), only
    // where active[i]), traced in packets of 8 that share the BVH traversal
    // while enough of their lanes are alive (Embree's hybrid mode).
    // blocked[i] = 1 where occluded (0
    // where inactive); the same answers as occluded() one ray at a time.
    void occluded_fan(const glm::vec3& origin, const glm::vec3* dirs, const uint8_t* active, size_t n, float tnear,
                      float tfar, uint8_t* blocked) const;
    RayHit intersect(const glm::vec3& origin, const glm::vec3& dir, float tnear, float tfar) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace snowfx::plugin::core
