// Re-fusing settled grains into a surface: grains -> level set
// (openvdb::tools::ParticlesToLevelSet, spheres of the grain radii) ->
// a morphological closing (dilate then erode by `closing` metres, so the
// gaps between touching grains fill and the surface reads as one snow body)
// -> mesh (volumeToMesh). Outward-wound triangles, area-weighted normals.
#pragma once

#include "grains/host_collision.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

struct FusedMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<uint32_t> indices;
    std::vector<float> snow_depth;  // per vertex: distance to the host (m), 0 without a host
};

// voxel_size > 0 should be at most 2/3 of the smallest radius (OpenVDB
// drops spheres under 1.5 voxels). host may be null.
FusedMesh fuse_grains(const std::vector<glm::vec4>& grains, float voxel_size, float closing, const HostSdf* host);

}  // namespace snowfx::plugin::grains
