// The path loop's vector arithmetic with every product that feeds a sum
// spelled as a fused multiply-add (simd::fmadd, rounded once), so that no
// contraction of a * b + c is left to the compiler.
//
// Why: the wavefront's path loop (integrator.cpp) is compiled more than once
// (as PathTracer::trace, and inlined into trace_path with n = 1), and GCC
// contracts a * b + c per copy, after inlining, at its own choice
// (-ffp-contract=fast is the default): two copies of the same source fused
// 18 and 11 products, so a lone path and the same path in a batch differed
// in the last bits. With the sums spelled out both copies (and any build,
// -ffp-contract=off included) compute the same bits (docs/renderer.md,
// "Writing a kernel once"). Sums are taken left to right, as glm writes
// them: x, then + y, then + z.
#pragma once

#include "render/perf/simd8.h"
#include "render/sampling/sampling.h"

#include <glm/glm.hpp>
#include <cmath>

namespace snowfx::render::path_math {

using simd::fmadd;

// a·b + c per component.
inline glm::vec3 fmadd(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    return {fmadd(a.x, b.x, c.x), fmadd(a.y, b.y, c.y), fmadd(a.z, b.z, c.z)};
}
inline glm::vec3 fmadd(float a, const glm::vec3& b, const glm::vec3& c) {
    return {fmadd(a, b.x, c.x), fmadd(a, b.y, c.y), fmadd(a, b.z, c.z)};
}

inline float dot(const glm::vec3& a, const glm::vec3& b) { return simd::dot3(a.x, a.y, a.z, b.x, b.y, b.z); }

// glm::normalize's v · (1 / sqrt(v·v)).
inline glm::vec3 normalize(const glm::vec3& v) { return v * (1.0f / std::sqrt(dot(v, v))); }

// The orthonormal frame of sampling.h's Frame(n) (Duff et al. 2017), built
// in place into *f (assigning a Frame went through a stack temporary whose
// reloads stalled on store forwarding, perf).
inline void set_frame(const glm::vec3& n, Frame* f) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
    f->x = {fmadd(sign * n.x * n.x, a, 1.0f), sign * b, -sign * n.x};
    f->y = {b, fmadd(n.y * n.y, a, sign), -n.y};
    f->z = n;
}
inline glm::vec3 to_local(const Frame& f, const glm::vec3& v) { return {dot(v, f.x), dot(v, f.y), dot(v, f.z)}; }
inline glm::vec3 to_world(const Frame& f, const glm::vec3& v) {
    return fmadd(v.z, f.z, fmadd(v.y, f.y, v.x * f.x));
}

// sampling.h's power_heuristic(f, g) = f² / (f² + g²).
inline float power_heuristic(float f, float g) {
    const float f2 = f * f;
    if (std::isinf(f2)) return 1.0f;
    const float sum = fmadd(g, g, f2);
    return sum > 0 ? f2 / sum : 0.0f;
}

}  // namespace snowfx::render::path_math
