// The OpenVDB side of LevelSetSdf, for the few files that include OpenVDB
// anyway (seeding, fusion, the generator): wrap an existing level set.
#pragma once

#include "grains/host_collision.h"

#include <openvdb/openvdb.h>

namespace snowfx::plugin::grains {

struct LevelSetSdf::Impl {
    openvdb::FloatGrid::ConstPtr grid;
    float voxel = 0, band = 0;
    glm::vec3 lo{0}, hi{0};
    // grid: a narrow-band level set with a uniform linear transform.
    explicit Impl(openvdb::FloatGrid::ConstPtr g);
};

}  // namespace snowfx::plugin::grains
