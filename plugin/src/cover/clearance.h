// The settler's vertical rays (settle.cpp): the height of free space above a
// point (a resting patch's snow top may rise no higher), whether anything
// stands straight above a fall's start (snow that slid in under a shelter),
// and the fall rays straight down. All of them pass the faces they graze.
#pragma once

#include "core/ray_scene.h"

#include <cmath>
#include <limits>

namespace snowfx::plugin::cover {

// The first face a vertical ray from o meets (dir_y = +1 up, -1 down),
// passing every face the ray runs along: a vertical wall is hit (by Embree's
// robust, watertight test) when o lies in its plane, on the wall's foot line
// or on the rim above it, and such a face bounds nothing above or below o
// (issue 25: a table tilted about z with its side walls vertical gave the
// ground at a wall's foot a clearance of 4.7 mm, or none, "inside", and the
// pile beside it stood 0.1 m above it; the same grazing hit counted a fall
// from a wall's foot line as under cover). A stack of more than 16 grazed
// faces is returned as a hit on the last one.
inline core::RayHit vertical_ray(const core::RayScene& scene, const glm::vec3& o, float dir_y) {
    float tnear = 0;
    core::RayHit h;
    for (int pass = 0; pass < 16; ++pass) {
        h = scene.intersect(o, glm::vec3(0, dir_y, 0), tnear, 1e30f);
        if (!h.hit) return h;
        const glm::vec3 n = h.geometric_normal;
        if (!(std::abs(n.y) <= 1e-4f * std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z))) return h;
        tnear = std::nextafter(h.t, std::numeric_limits<float>::infinity());
    }
    return h;
}

// Height of free space above q: to the first surface above, or q itself when
// that surface is seen from behind (inside a solid). `lift` (m): the ray
// starts that far above q, off q's own surface.
inline double clearance_above(const core::RayScene& scene, const glm::vec3& q, double lift) {
    const core::RayHit h = vertical_ray(scene, q + glm::vec3(0, float(lift), 0), 1.0f);
    if (!h.hit) return std::numeric_limits<double>::infinity();
    if (h.geometric_normal.y > 0) return q.y;
    return q.y + lift + h.t;
}

// Is there anything straight above point o (a ray from o itself)?
inline bool covered_above(const core::RayScene& scene, const glm::vec3& o) { return vertical_ray(scene, o, 1.0f).hit; }

}  // namespace snowfx::plugin::cover
