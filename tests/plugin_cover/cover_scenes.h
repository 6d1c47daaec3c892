// Small world-space scenes for the cover and mold tests (InputMesh directly,
// so the C++ pipeline is tested without the C boundary).
#pragma once

#include "abi/generator.h"
#include "core/mesh.h"
#include "cover/coverage.h"
#include "snowfx/common/constants.h"

#include <cmath>

namespace snowfx::test {

using plugin::InputMesh;

inline InputMesh finish(InputMesh m, const char* name, uint32_t id) {
    m.name = name;
    m.object_id = id;
    m.flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    m.normals = plugin::core::vertex_normals(m.positions, m.indices);
    return m;
}

// Square of side `size` (x, z), n x n quads, at height y, facing up.
inline InputMesh plane(float size, int n, float y = 0, const char* name = "ground", uint32_t id = 1) {
    InputMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({-size / 2 + size * i / n, y, -size / 2 + size * j / n});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    return finish(std::move(m), name, id);
}

// A plane tilted by `deg` about the z axis (rising toward +x), centred at the origin.
inline InputMesh tilted_plane(float size, int n, double deg) {
    InputMesh m = plane(size, n, 0, "slope", 1);
    const double a = deg * snowfx::common::kPi / 180.0;
    for (auto& p : m.positions) p = {float(p.x * std::cos(a)), float(p.x * std::sin(a)), p.z};
    return finish(std::move(m), "slope", 1);
}

inline InputMesh box(glm::vec3 lo, glm::vec3 hi, const char* name = "box", uint32_t id = 2) {
    InputMesh m;
    for (int k = 0; k < 8; ++k) m.positions.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
    m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    return finish(std::move(m), name, id);
}

inline void scale_mesh(InputMesh& m, float k) {
    for (auto& p : m.positions) p *= k;
}

// Area-weighted mean of a per-vertex field over the vertices that pass `keep`.
template <class Keep>
double mean_over(const plugin::cover::CoveredSurface& c, const std::vector<double>& f, Keep keep) {
    double s = 0, a = 0;
    for (size_t v = 0; v < c.positions.size(); ++v)
        if (keep(c.positions[v])) s += f[v] * c.area[v], a += c.area[v];
    return a > 0 ? s / a : std::nan("");
}

// Vertical fall, one ray (no penumbra), stability on with the fluffy repose
// angle and a 10 % dusting: the settling tests' cover of depth h0. These
// tests look at the settled snow itself, so cohesion (which smooths it at the
// depth scale afterwards, cohesion.cpp) is off.
inline plugin::cover::CoverSettings settling_settings(double h0, double spacing) {
    plugin::cover::CoverSettings s;
    s.cohesion = 0;
    s.patch_thickness = 0;
    s.depth = h0;
    s.spread_deg = 0;
    s.rays = 1;
    s.stability = true;
    s.repose_deg = 50;
    s.dusting = 0.1;
    s.sample_spacing = spacing;
    return s;
}

}  // namespace snowfx::test
