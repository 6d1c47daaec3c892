// The mold's grid behind a lock-free LevelSetSdf (see mold_region.h).
#include "grains/mold_region.h"

#include "grains/host_collision_vdb.h"
#include "mold/vdb_grid.h"  // mold::Sdf::Impl (the grid), read only

namespace snowfx::plugin::grains {

std::shared_ptr<const LevelSetSdf> mold_region(const plugin::mold::Sdf& mold) {
    return std::make_shared<LevelSetSdf>(std::make_unique<LevelSetSdf::Impl>(mold.impl().grid));
}

}  // namespace snowfx::plugin::grains
