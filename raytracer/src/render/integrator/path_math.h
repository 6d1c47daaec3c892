// The path loop's vector arithmetic with every product that feeds a sum
// spelled as a fused multiply-add (simd::fmadd, rounded once), so that no
// contraction of a * b + c is left to the compiler.
//
// Why: GCC contracts a * b + c per copy of inlined code, at its own choice
// (-ffp-contract=fast is the default). When the wavefront's path loop was
// one function compiled twice (as PathTracer::trace, and inlined into
// trace_path with n = 1), the two copies of the same source fused 18 and 11
// products, so a lone path and the same path in a batch differed in the
// last bits. The stages now live in their own files (path_stages.h), but
// any inlining may copy them again. With the sums spelled out every copy
// (and any build, -ffp-contract=off included) computes the same bits
// (docs/renderer.md, "Writing a kernel once"). Sums are taken left to right, as glm writes
// them: x, then + y, then + z. The shading frame and the power heuristic
// are sampling.h's Frame and power_heuristic, spelled the same way there.
#pragma once

#include "render/perf/simd8.h"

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

}  // namespace snowfx::render::path_math
