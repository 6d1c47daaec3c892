// What grains collide with: the host object as a signed distance field.
//
// distance() < 0 inside the host, > 0 outside; normal() points out of the
// host (the direction that reduces penetration). The solver only needs these
// two queries, so analytic shapes (tests) and an OpenVDB level set of any
// triangle mesh (production) are interchangeable. All queries are const and
// safe to call from many threads at once.
//
// OpenVDB stays out of this header (it is slow to compile): LevelSetSdf
// holds its grid behind a pointer.
#pragma once

#include <glm/glm.hpp>
#include <cstdint>
#include <memory>
#include <vector>

namespace snowfx::plugin::grains {

class HostSdf {
public:
    virtual ~HostSdf() = default;
    // Signed distance (m) at p.
    virtual float distance(const glm::vec3& p) const = 0;
    // Outward unit normal (gradient of the distance) at p; may be zero far
    // from a sampled surface, where no collision can happen anyway.
    virtual glm::vec3 normal(const glm::vec3& p) const = 0;
    // Both at once (the solver's query): sampled fields override it to read
    // their stencil once instead of once for the distance and again for
    // every difference of the normal.
    virtual float distance_and_normal(const glm::vec3& p, glm::vec3& n) const {
        n = normal(p);
        return distance(p);
    }
};

// Half-space below a plane: points with dot(n, p) < offset are inside.
class PlaneSdf final : public HostSdf {
public:
    PlaneSdf(const glm::vec3& normal, float offset);
    float distance(const glm::vec3& p) const override;
    glm::vec3 normal(const glm::vec3&) const override { return n_; }
private:
    glm::vec3 n_;
    float offset_;
};

// A solid axis-aligned box (exact Euclidean distance inside and outside).
class BoxSdf final : public HostSdf {
public:
    BoxSdf(const glm::vec3& center, const glm::vec3& half_extent);
    float distance(const glm::vec3& p) const override;
    glm::vec3 normal(const glm::vec3& p) const override;
private:
    glm::vec3 c_, h_;
};

// The union of several hosts (the smallest distance wins).
class UnionSdf final : public HostSdf {
public:
    explicit UnionSdf(std::vector<std::shared_ptr<const HostSdf>> parts);
    float distance(const glm::vec3& p) const override;
    glm::vec3 normal(const glm::vec3& p) const override;
private:
    std::vector<std::shared_ptr<const HostSdf>> parts_;
};

// A narrow-band OpenVDB level set (openvdb::tools::meshToLevelSet) of a
// closed triangle mesh, sampled trilinearly; the normal is the gradient of
// that trilinear interpolant, read from the same eight voxels as the
// distance (one lock-free accessor per query). Far outside the band the
// distance is the band's background value (positive outside, negative
// inside), which is all a collision test needs.
class LevelSetSdf final : public HostSdf {
public:
    // voxel_size (m) > 0; half_width_voxels >= 3: the band must be wider than
    // the largest grain radius plus the largest step a grain makes.
    LevelSetSdf(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                float voxel_size, float half_width_voxels);
    struct Impl;  // defined in host_collision_vdb.h (wraps an existing FloatGrid)
    explicit LevelSetSdf(std::unique_ptr<Impl> impl);
    ~LevelSetSdf() override;
    LevelSetSdf(const LevelSetSdf&) = delete;
    LevelSetSdf& operator=(const LevelSetSdf&) = delete;

    float distance(const glm::vec3& p) const override;
    glm::vec3 normal(const glm::vec3& p) const override;
    float distance_and_normal(const glm::vec3& p, glm::vec3& n) const override;

    float voxel_size() const;
    float band_width() const;  // half-width of the narrow band (m)
    // World-space bounds of the active voxels (the surface's neighbourhood).
    void bounds(glm::vec3& lo, glm::vec3& hi) const;
    // The grid itself, for code that includes host_collision_vdb.h.
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace snowfx::plugin::grains
