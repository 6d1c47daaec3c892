// The snow mold's level set (mold/mold.h Sdf) seen as a HostSdf, so grains
// can be seeded inside it or collide with it like any host.
//
// mold::Sdf's reads register an OpenVDB accessor per call (a lock in the
// tree: the worker threads queue on it); the LevelSetSdf returned here
// shares the mold's grid and reads it through lock-free accessors.
#pragma once

#include "grains/host_collision.h"
#include "mold/mold.h"

#include <memory>

namespace snowfx::plugin::grains {

// Shares (does not copy) the mold's grid; the mold may be released after.
std::shared_ptr<const LevelSetSdf> mold_region(const plugin::mold::Sdf& mold);

}  // namespace snowfx::plugin::grains
