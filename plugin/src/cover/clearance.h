// Height of free space above a point of a covered surface (settle.cpp: a
// resting patch's snow top may rise no higher): to the first surface above,
// or the point itself when that surface is seen from behind (inside a solid).
#pragma once

#include "core/ray_scene.h"

#include <cmath>
#include <limits>

namespace snowfx::plugin::cover {

// `lift` (m): the ray starts that far above q, off q's own surface. A face
// the vertical ray runs along (a vertical wall, hit when q lies on the wall's
// foot line or on the rim above it: issue 25, a table tilted about z with
// its side walls vertical) bounds nothing above q: the ray goes on past it.
// Without this the grazing hit gave the ground at a wall's foot a clearance
// of 4.7 mm (or none, "inside"), and the pile beside it stood 0.1 m above it.
inline double clearance_above(const core::RayScene& scene, const glm::vec3& q, double lift) {
    const glm::vec3 o = q + glm::vec3(0, float(lift), 0);
    float tnear = 0;
    for (int pass = 0; pass < 16; ++pass) {
        const core::RayHit h = scene.intersect(o, glm::vec3(0, 1, 0), tnear, 1e30f);
        if (!h.hit) return std::numeric_limits<double>::infinity();
        const glm::vec3 n = h.geometric_normal;
        if (std::abs(n.y) <= 1e-4f * std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z)) {
            tnear = std::nextafter(h.t, std::numeric_limits<float>::infinity());
            continue;
        }
        if (n.y > 0) return q.y;
        return q.y + lift + h.t;
    }
    return q.y + lift + tnear;  // a stack of grazed faces: as the last one
}

}  // namespace snowfx::plugin::cover
