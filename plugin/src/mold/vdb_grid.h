// OpenVDB types behind mold::Sdf. Included only by .cpp files (OpenVDB's
// headers are slow to compile: keep them out of headers others include):
// mold/*.cpp, and grains/mold_region.cpp, which shares the grid read-only
// behind its own lock-free accessors instead of copying it.
#pragma once

#include "mold/mold.h"

#include <openvdb/openvdb.h>

namespace snowfx::plugin::mold {

struct Sdf::Impl {
    openvdb::FloatGrid::Ptr grid;
    double band = 0;  // m
};

// openvdb::initialize(), once.
void ensure_openvdb();

// A level-set grid's transform for a voxel size (cell-centred at the origin).
openvdb::math::Transform::Ptr voxel_transform(double voxel_size);

}  // namespace snowfx::plugin::mold

namespace snowfx::plugin::mold {
// Narrow-band level set of a triangle mesh (world space): signed by OpenVDB
// when `closed`, otherwise by the side of the closest triangle.
// `closest_triangle` (optional) receives the closest triangle per band voxel.
openvdb::FloatGrid::Ptr mesh_level_set(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                       double voxel, float band_voxels, bool closed,
                                       openvdb::Int32Grid* closest_triangle);
}  // namespace snowfx::plugin::mold

namespace snowfx::plugin::mold {
// host_sdf limited to the neighbourhood of `near` (the snow's level set):
// meshes whose bounds are more than the band from its active leaves are left
// out, and open meshes (a ground, a terrain) keep only the triangles within
// the band of them, so a large ground under a small object costs only the
// patch under the snow. Closed meshes are kept whole (their sign needs it).
std::shared_ptr<const Sdf> host_sdf_near(const std::vector<InputMesh>& meshes, uint32_t flag_mask, double voxel_size,
                                         double band_m, const openvdb::FloatGrid& near);
}  // namespace snowfx::plugin::mold
