// Marching triangles on the hexagonal lattice (see planar_mesh.h).
#include "flakes/flake_relief.h"
#include "flakes/planar_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace snowfx::plugin::flakes {

std::vector<std::array<uint32_t, 2>> PlanarMesh::boundary_edges() const {
    std::unordered_map<uint64_t, int> count;
    count.reserve(triangles.size() * 3);
    auto key = [](uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); };
    for (auto& t : triangles)
        for (int k = 0; k < 3; ++k) ++count[key(t[k], t[(k + 1) % 3])];
    std::vector<std::array<uint32_t, 2>> out;
    for (auto& t : triangles)
        for (int k = 0; k < 3; ++k)
            if (count[key(t[k], t[(k + 1) % 3])] == 1) out.push_back({t[k], t[(k + 1) % 3]});
    return out;
}

int64_t solid_triangle_count(const PlanarMesh& mesh) {
    return 2 * int64_t(mesh.triangles.size()) + 2 * int64_t(mesh.boundary_edges().size());
}

PlanarMesh contour_ice(const FlakeRaster& raster) {
    PlanarMesh m;
    const int L = raster.extent();
    const int n = 2 * L + 1;
    auto cell = [&](int q, int r) { return (q + L) * n + (r + L); };
    // Lattice vertices and lattice-edge points, created on first use.
    std::vector<int32_t> vertex_id(size_t(n) * n, -1);
    std::vector<int32_t> edge_id(size_t(n) * n * 3, -1);  // directions (1,0), (0,1), (-1,1)
    auto lattice_vertex = [&](int q, int r) -> uint32_t {
        int32_t& id = vertex_id[cell(q, r)];
        if (id < 0) {
            id = int32_t(m.xy.size());
            double x, y;
            cell_centre(q, r, x, y);
            m.xy.push_back({x, y});
            m.height.push_back(raster.relief(q, r));
        }
        return uint32_t(id);
    };
    // Point on the edge from (q, r) along direction `dir` where s crosses 1.
    auto edge_point = [&](int q, int r, int dir) -> uint32_t {
        int32_t& id = edge_id[size_t(cell(q, r)) * 3 + dir];
        if (id < 0) {
            static const int dq[3] = {1, 0, -1}, dr[3] = {0, 1, 1};
            const int q2 = q + dq[dir], r2 = r + dr[dir];
            const double s1 = raster.s(q, r), s2 = raster.s(q2, r2);
            double t = (1.0 - s1) / (s2 - s1);  // s1, s2 on opposite sides of 1
            t = std::clamp(t, 0.1, 0.9);
            double x1, y1, x2, y2;
            cell_centre(q, r, x1, y1);
            cell_centre(q2, r2, x2, y2);
            id = int32_t(m.xy.size());
            m.xy.push_back({x1 + t * (x2 - x1), y1 + t * (y2 - y1)});
            // The outline's height: the ice end's relief at the outline value.
            m.height.push_back(0.35);
        }
        return uint32_t(id);
    };
    struct Corner { int q, r; };
    // Edge between corners i and i+1 of a lattice triangle, as (origin, dir).
    auto emit = [&](const Corner c[3], const int eq[3], const int er[3], const int ed[3]) {
        bool in[3];
        for (int k = 0; k < 3; ++k) in[k] = raster.ice(c[k].q, c[k].r);
        if (!in[0] && !in[1] && !in[2]) return;
        uint32_t poly[4];
        int count = 0;
        for (int k = 0; k < 3; ++k) {
            if (in[k]) poly[count++] = lattice_vertex(c[k].q, c[k].r);
            if (in[k] != in[(k + 1) % 3]) poly[count++] = edge_point(eq[k], er[k], ed[k]);
        }
        for (int k = 1; k + 1 < count; ++k) m.triangles.push_back({poly[0], poly[k], poly[k + 1]});
    };
    for (int q = -L; q < L; ++q)
        for (int r = -L; r < L; ++r) {
            // Up triangle (q,r) (q+1,r) (q,r+1); down triangle (q+1,r) (q+1,r+1) (q,r+1). Both CCW.
            const Corner up[3] = {{q, r}, {q + 1, r}, {q, r + 1}};
            const int uq[3] = {q, q + 1, q}, ur[3] = {r, r, r}, ud[3] = {0, 2, 1};
            emit(up, uq, ur, ud);
            const Corner down[3] = {{q + 1, r}, {q + 1, r + 1}, {q, r + 1}};
            const int dq[3] = {q + 1, q, q + 1}, dr[3] = {r, r + 1, r}, dd[3] = {1, 0, 2};
            emit(down, dq, dr, dd);
        }
    return m;
}

}  // namespace snowfx::plugin::flakes
