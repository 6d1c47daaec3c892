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

int64_t wedge_outline_edges(const PlanarMesh& mesh) {
    int64_t n = 0;
    for (auto& e : mesh.boundary_edges()) n += (mesh.mirror[e[0]] & mesh.mirror[e[1]]) == 0;
    return n;
}

int64_t solid_triangle_count(const PlanarMesh& mesh) {
    const int64_t outline = mesh.mirror.empty() ? int64_t(mesh.boundary_edges().size()) : wedge_outline_edges(mesh);
    return 2 * int64_t(mesh.triangles.size()) + 2 * outline;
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

namespace snowfx::plugin::flakes {

PlanarMesh contour_ice_wedge(const FlakeRaster& raster) {
    PlanarMesh m;
    const int L = raster.extent();
    const int n = 2 * L + 1;
    auto cell = [&](int q, int r) { return (q + L) * n + (r + L); };
    std::vector<int32_t> vertex_id(size_t(n) * n, -1);
    std::vector<int32_t> edge_id(size_t(n) * n * 3, -1);  // directions (1,0), (0,1), (-1,1)
    std::vector<int32_t> mid_id(size_t(n) * n, -1);       // midpoints of direction-2 edges on the 30° line
    static const int dq[3] = {1, 0, -1}, dr[3] = {0, 1, 1};
    auto add = [&](double x, double y, double h, uint8_t mirror) {
        m.xy.push_back({x, y});
        m.height.push_back(h);
        m.mirror.push_back(mirror);
        return uint32_t(m.xy.size() - 1);
    };
    // A polygon corner: its vertex, g = q − r (≥ 0 inside the wedge) and the
    // triangle edges (bit k: edge k) it lies on.
    struct Corner { uint32_t id; double g; int edges; };
    auto lattice_vertex = [&](int q, int r, int edges) -> Corner {
        int32_t& id = vertex_id[size_t(cell(q, r))];
        if (id < 0) {
            double x, y;
            cell_centre(q, r, x, y);
            const uint8_t mirror = (r == 0 ? PlanarMesh::kOnAxis : 0) | (q == r ? PlanarMesh::kOnDiagonal : 0);
            id = int32_t(add(x, y, raster.relief(q, r), mirror));
        }
        return {uint32_t(id), double(q - r), edges};
    };
    // Where s crosses 1 on the lattice edge from (q, r) along `dir` (as contour_ice places it).
    auto edge_point = [&](int q, int r, int dir, int edges) -> Corner {
        const int q2 = q + dq[dir], r2 = r + dr[dir];
        const double s1 = raster.s(q, r), s2 = raster.s(q2, r2);
        const double t = std::clamp((1.0 - s1) / (s2 - s1), 0.1, 0.9);
        int32_t& id = edge_id[size_t(cell(q, r)) * 3 + dir];
        if (id < 0) {
            double x1, y1, x2, y2;
            cell_centre(q, r, x1, y1);
            cell_centre(q2, r2, x2, y2);
            const uint8_t mirror = dir == 0 && r == 0 ? PlanarMesh::kOnAxis : 0;
            id = int32_t(add(x1 + t * (x2 - x1), y1 + t * (y2 - y1), 0.35, mirror));
        }
        return {uint32_t(id), double(q - r) + t * double(dq[dir] - dr[dir]), edges};
    };
    std::vector<Corner> poly, clipped;
    // One lattice triangle: corners c, edge k from corner k to k+1 starting at
    // (eq[k], er[k]) along ed[k]; its ice polygon clipped to g ≥ 0, fanned.
    auto emit = [&](const int cq[3], const int cr[3], const int eq[3], const int er[3], const int ed[3]) {
        bool in[3];
        for (int k = 0; k < 3; ++k) in[k] = raster.ice(cq[k], cr[k]);
        if (!in[0] && !in[1] && !in[2]) return;
        poly.clear();
        for (int k = 0; k < 3; ++k) {
            if (in[k]) poly.push_back(lattice_vertex(cq[k], cr[k], (1 << k) | (1 << ((k + 2) % 3))));
            if (in[k] != in[(k + 1) % 3]) poly.push_back(edge_point(eq[k], er[k], ed[k], 1 << k));
        }
        clipped.clear();
        for (size_t i = 0; i < poly.size(); ++i) {
            const Corner& a = poly[i];
            const Corner& b = poly[(i + 1) % poly.size()];
            if (a.g >= 0) clipped.push_back(a);
            if (!((a.g > 0 && b.g < 0) || (a.g < 0 && b.g > 0))) continue;
            const int along = a.edges & b.edges;  // the triangle edge both lie on, if any
            int k = 0;
            while (along && !(along & (1 << k))) ++k;
            if (along && ed[k] == 2) {
                // On a direction-2 lattice edge the 30° line passes through its midpoint.
                int32_t& id = mid_id[size_t(cell(eq[k], er[k]))];
                if (id < 0) {
                    const glm::dvec2 p = 0.5 * (m.xy[a.id] + m.xy[b.id]);
                    id = int32_t(add(p.x, p.y, 0.5 * (m.height[a.id] + m.height[b.id]), PlanarMesh::kOnDiagonal));
                }
                clipped.push_back({uint32_t(id), 0.0, 0});
                continue;
            }
            const double lambda = a.g / (a.g - b.g);
            const glm::dvec2 p = m.xy[a.id] + lambda * (m.xy[b.id] - m.xy[a.id]);
            const double h = m.height[a.id] + lambda * (m.height[b.id] - m.height[a.id]);
            clipped.push_back({add(p.x, p.y, h, PlanarMesh::kOnDiagonal), 0.0, 0});
        }
        if (clipped.size() < 3) return;
        for (size_t k = 1; k + 1 < clipped.size(); ++k) {
            const glm::dvec2 &p0 = m.xy[clipped[0].id], &p1 = m.xy[clipped[k].id], &p2 = m.xy[clipped[k + 1].id];
            if ((p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x) <= 0) continue;  // a sliver on the line
            m.triangles.push_back({clipped[0].id, clipped[k].id, clipped[k + 1].id});
        }
    };
    for (int r = 0; r < L; ++r)
        for (int q = std::max(-L, r - 1); q < L; ++q) {
            const int uq[3] = {q, q + 1, q}, ur[3] = {r, r, r + 1};
            const int ueq[3] = {q, q + 1, q}, uer[3] = {r, r, r}, ued[3] = {0, 2, 1};
            emit(uq, ur, ueq, uer, ued);
            const int wq[3] = {q + 1, q + 1, q}, wr[3] = {r, r + 1, r + 1};
            const int weq[3] = {q + 1, q, q + 1}, wer[3] = {r, r + 1, r}, wed[3] = {1, 0, 2};
            emit(wq, wr, weq, wer, wed);
        }
    return m;
}

PlanarMesh unfold_wedge(const PlanarMesh& w) {
    PlanarMesh out;
    const size_t nv = w.xy.size();
    const double c60 = 0.5, s60 = std::sqrt(3.0) / 2;
    // The mirror vertices each copy shares with its neighbours: ray j (at j·30°)
    // lies between copies j−1 and j; the centre is shared by all.
    std::unordered_map<uint64_t, uint32_t> shared;
    std::vector<uint32_t> id(nv);
    for (int copy = 0; copy < 12; ++copy) {
        const int turn = copy / 2;
        const bool reflect = copy % 2 == 1;
        for (size_t v = 0; v < nv; ++v) {
            const uint8_t mirror = w.mirror[v];
            uint64_t key = ~0ull;
            if (mirror == (PlanarMesh::kOnAxis | PlanarMesh::kOnDiagonal)) key = uint64_t(12) * nv;
            else if (mirror == PlanarMesh::kOnAxis) key = uint64_t((2 * turn + (reflect ? 2 : 0)) % 12) * nv + v;
            else if (mirror == PlanarMesh::kOnDiagonal) key = uint64_t(2 * turn + 1) * nv + v;
            if (key != ~0ull) {
                auto it = shared.find(key);
                if (it != shared.end()) { id[v] = it->second; continue; }
            }
            glm::dvec2 p = w.xy[v];
            if (reflect) p = {c60 * p.x + s60 * p.y, s60 * p.x - c60 * p.y};  // about the 30° line
            for (int k = 0; k < turn; ++k) p = {c60 * p.x - s60 * p.y, s60 * p.x + c60 * p.y};
            id[v] = uint32_t(out.xy.size());
            out.xy.push_back(p);
            out.height.push_back(w.height[v]);
            if (key != ~0ull) shared.emplace(key, id[v]);
        }
        for (const auto& t : w.triangles) {
            if (reflect) out.triangles.push_back({id[t[0]], id[t[2]], id[t[1]]});  // a reflection turns the winding
            else out.triangles.push_back({id[t[0]], id[t[1]], id[t[2]]});
        }
    }
    return out;
}

}  // namespace snowfx::plugin::flakes
