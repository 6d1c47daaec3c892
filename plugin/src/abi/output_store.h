// Plugin-owned result storage: a generator's Output plus the C views of it
// that the host reads until it calls release().
#pragma once

#include "abi/generator.h"

struct snowfx_result {
    snowfx::plugin::Output data;
    snowfx_output view{};
    std::vector<snowfx_mesh_out> meshes, prototypes;
    std::vector<std::vector<snowfx_attribute>> mesh_attributes, prototype_attributes;
    std::vector<snowfx_points_out> points;
    std::vector<snowfx_instances_out> instances;
    std::vector<snowfx_image_out> images;
    std::vector<snowfx_stat> stats;
    std::vector<snowfx_particle_medium_out> media;
};

namespace snowfx::plugin {
// Takes ownership of `out` and builds the C views (which point into it).
snowfx_result* make_result(Output&& out);
}  // namespace snowfx::plugin
