#include "accumulation/terrain.h"

#include "abi/generator.h"
#include "snowfx/common/perlin.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace snowfx::plugin::accumulation {

Heightfield make_perlin_terrain(const TerrainSettings& s, uint64_t seed) {
    const double dx = s.size / double(s.resolution - 1);
    Heightfield f(s.resolution, s.resolution, -0.5 * s.size, -0.5 * s.size, dx);
    const common::Perlin<float> noise(seed ^ 0x7465727261696Eull);
    tbb::parallel_for(tbb::blocked_range<int>(0, f.nz(), 8), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j)
            for (int i = 0; i < f.nx(); ++i) {
                const float x = float((f.x0() + i * dx) * s.frequency);
                const float z = float((f.z0() + j * dx) * s.frequency);
                f.ground()[f.index(i, j)] = float(s.height) * noise.fbm(x, 0.37f, z, s.octaves);
            }
    });
    f.refresh_top();
    return f;
}

std::vector<glm::vec3> terrain_colors(const TerrainSettings& s, const Heightfield& f, uint64_t seed) {
    const common::Perlin<float> noise(seed ^ 0x636F6C6F72ull);  // separate octaves: colour is not altitude
    std::vector<glm::vec3> c(f.size());
    const glm::vec3 lo(s.color_low), hi(s.color_high);
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const float x = float((f.x0() + i * f.dx()) * s.color_frequency);
            const float z = float((f.z0() + j * f.dx()) * s.color_frequency);
            const float u = std::clamp(0.5f + 0.9f * noise.fbm(x, 0.71f, z, s.color_octaves), 0.0f, 1.0f);
            c[f.index(i, j)] = lo + (hi - lo) * u;
        }
    return c;
}

Heightfield rasterise_meshes(const std::vector<MeshView>& meshes, int resolution, double margin) {
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const MeshView& m : meshes)
        for (const glm::vec3& p : *m.positions) {
            lo = glm::min(lo, glm::dvec3(p));
            hi = glm::max(hi, glm::dvec3(p));
        }
    // User input (a scene's or a binding's meshes; the context has refused
    // non-finite vertices): an invalid-argument error naming what was
    // expected, not a heightfield precondition failure.
    if (!(hi.x >= lo.x))
        throw plugin::InvalidArgument("terrain: 'meshes' expected target meshes with vertices, got none");
    if (!(std::max(hi.x - lo.x, hi.z - lo.z) > 0))
        throw plugin::InvalidArgument("terrain: 'meshes' expected target meshes spanning a horizontal extent, got a "
                                      "single point or a vertical line in x-z");
    lo -= margin; hi += margin;
    const double extent = std::max(hi.x - lo.x, hi.z - lo.z);
    const double dx = extent / double(resolution - 1);
    const int nx = std::max(2, int(std::ceil((hi.x - lo.x) / dx)) + 1);
    const int nz = std::max(2, int(std::ceil((hi.z - lo.z) / dx)) + 1);
    Heightfield f(nx, nz, lo.x, lo.z, dx);
    const float none = -std::numeric_limits<float>::max();
    std::fill(f.ground().begin(), f.ground().end(), none);
    // Serial over triangles, a max per node: order-independent.
    for (const MeshView& m : meshes) {
        const auto& P = *m.positions;
        const auto& I = *m.indices;
        for (size_t t = 0; t + 2 < I.size(); t += 3) {
            const glm::dvec3 a(P[I[t]]), b(P[I[t + 1]]), c(P[I[t + 2]]);
            const double det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
            if (std::fabs(det) < 1e-20) continue;  // vertical triangle: seen edge-on from above
            const int i0 = std::max(0, int(std::ceil((std::min({a.x, b.x, c.x}) - f.x0()) / dx)));
            const int i1 = std::min(nx - 1, int(std::floor((std::max({a.x, b.x, c.x}) - f.x0()) / dx)));
            const int j0 = std::max(0, int(std::ceil((std::min({a.z, b.z, c.z}) - f.z0()) / dx)));
            const int j1 = std::min(nz - 1, int(std::floor((std::max({a.z, b.z, c.z}) - f.z0()) / dx)));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const double x = f.x0() + i * dx, z = f.z0() + j * dx;
                    const double u = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / det;
                    const double v = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / det;
                    if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
                    const float y = float(a.y + u * (b.y - a.y) + v * (c.y - a.y));
                    float& g = f.ground()[f.index(i, j)];
                    g = std::max(g, y);
                }
        }
    }
    for (float& g : f.ground())
        if (g == none) g = float(lo.y + margin);  // uncovered: the lowest height of the meshes
    f.refresh_top();
    return f;
}

}  // namespace snowfx::plugin::accumulation
