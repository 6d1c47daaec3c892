// Warps from the unit square to directions and discs, orthonormal frames,
// and the MIS power heuristic. Inline: used on every bounce (trig through
// fast_trig.h, not libm calls).
#pragma once

#include "render/perf/fast_trig.h"
#include "render/perf/simd8.h"
#include "snowfx/common/constants.h"

#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>

namespace snowfx::render {

// The renderer works in float: its names for common::kPiF and kInvPiF.
constexpr float kPi = common::kPiF;
constexpr float kInvPi = common::kInvPiF;

inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float max_component(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
inline float luminance(const glm::vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// Shirley-Chiu concentric map of the square onto the unit disc: the one-lane
// instance of simd::concentric_disk (one kernel for a lane and a batch).
inline glm::vec2 sample_concentric_disk(glm::vec2 u) {
    glm::vec2 p;
    simd::concentric_disk(u.x, u.y, &p.x, &p.y);
    return p;
}

inline glm::vec3 sample_cosine_hemisphere(glm::vec2 u) {
    const glm::vec2 d = sample_concentric_disk(u);
    return {d.x, d.y, safe_sqrt(simd::one_minus_squares(d.x, d.y))};
}

inline glm::vec3 sample_uniform_sphere(glm::vec2 u) {
    const float z = 1 - 2 * u.x, r = safe_sqrt(1 - z * z);
    float s, c;
    fast::sincos(2 * kPi * u.y, &s, &c);
    return {r * c, r * s, z};
}

// Uniform in the cone of half-angle acos(cos_max) around +z.
inline glm::vec3 sample_uniform_cone(glm::vec2 u, float cos_max) {
    const float c = (1 - u.x) + u.x * cos_max, s = safe_sqrt(1 - c * c);
    float sp, cp;
    fast::sincos(2 * kPi * u.y, &sp, &cp);
    return {s * cp, s * sp, c};
}

// The MIS power heuristic (β = 2): f² / (f² + g²). Its sum is spelled as
// f² + g·g rounded once, as every product-sum the path loop shares is
// (docs/renderer.md, "Writing a kernel once").
inline float power_heuristic(float f, float g) {
    const float f2 = f * f;
    if (std::isinf(f2)) return 1.0f;
    const float sum = simd::fmadd(g, g, f2);
    return sum > 0 ? f2 / sum : 0.0f;
}

// Orthonormal frame with z = n (Duff et al. 2017), used by every material,
// light and the path loop. Every product that feeds a sum is spelled
// simd::fmadd, so the frame has the same bits wherever it is inlined (the
// path loop is compiled more than once; docs/renderer.md, "Writing a kernel
// once"); sums run left to right, as glm writes them.
struct Frame {
    glm::vec3 x, y, z;
    explicit Frame(const glm::vec3& n) { set(n); }
    // Rebuilds the frame in place: the path loop keeps one per path, and
    // assigning it a new Frame went through a stack temporary whose 16-byte
    // reloads stalled on store forwarding (perf).
    void set(const glm::vec3& n) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
        x = {simd::fmadd(sign * n.x * n.x, a, 1.0f), sign * b, -sign * n.x};
        y = {b, simd::fmadd(n.y * n.y, a, sign), -n.y};
        z = n;
    }
    glm::vec3 to_local(const glm::vec3& v) const {
        return {simd::dot3(v.x, v.y, v.z, x.x, x.y, x.z), simd::dot3(v.x, v.y, v.z, y.x, y.y, y.z),
                simd::dot3(v.x, v.y, v.z, z.x, z.y, z.z)};
    }
    // v.x·x + v.y·y + v.z·z per component.
    glm::vec3 to_world(const glm::vec3& v) const {
        return {simd::fmadd(v.z, z.x, simd::fmadd(v.y, y.x, v.x * x.x)),
                simd::fmadd(v.z, z.y, simd::fmadd(v.y, y.y, v.x * x.y)),
                simd::fmadd(v.z, z.z, simd::fmadd(v.y, y.z, v.x * x.z))};
    }
};

}  // namespace snowfx::render
