// Graded sample spacing: a target that reaches far beyond the others (the
// ground around a statue, a terrain around a lantern) needs the fine spacing
// only where the others matter to it, inside their footprint (seen along the
// fall) and a margin around it: their shadow, its penumbra, and the snow they
// shed (the drip line and its pile). Farther out its edges grow gradually, by
// half the extra distance, up to far_spacing.
#pragma once

#include "core/mesh.h"
#include "cover/settings.h"

#include <functional>

namespace snowfx::plugin::cover {

struct SpacingField {
    std::function<float(const glm::vec3&)> max_edge;  // empty: uniform `spacing` over the whole target
    double estimated_vertices = 0;                    // about 2.3 A / L^2 summed over the target
};

// `others`: every other target (welded); `margin`: the distance beyond their
// footprint that keeps the fine spacing.
SpacingField graded_spacing(const core::TriMesh& target, const std::vector<const core::TriMesh*>& others,
                            const glm::dvec3& fall, double spacing, double far, double margin);

}  // namespace snowfx::plugin::cover
