#include "cover/surface_graph.h"

#include <algorithm>

namespace snowfx::plugin::cover {

SurfaceGraph build_graph(const std::vector<CoveredSurface>& surfaces) {
    SurfaceGraph g;
    uint32_t nv = 0;
    for (const auto& c : surfaces) g.offset.push_back(nv), nv += uint32_t(c.positions.size());
    std::vector<std::vector<uint32_t>> nb(nv), vt(nv);
    g.boundary_out.assign(nv, glm::dvec2(0));
    for (size_t si = 0; si < surfaces.size(); ++si) {
        const CoveredSurface& c = surfaces[si];
        const uint32_t o = g.offset[si];
        // Sorted undirected edges: an edge used by one triangle is a free boundary.
        std::vector<std::pair<uint64_t, uint32_t>> edges;  // (key, local face * 3 + edge)
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t t = uint32_t(g.tris.size() / 3);
            for (int e = 0; e < 3; ++e) {
                uint32_t a = c.indices[f + e], b = c.indices[f + (e + 1) % 3];
                g.tris.push_back(o + a);
                vt[o + a].push_back(t);
                nb[o + a].push_back(o + b), nb[o + b].push_back(o + a);
                edges.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(f + e)});
            }
        }
        std::sort(edges.begin(), edges.end());
        for (size_t i = 0; i < edges.size();) {
            size_t j = i;
            while (j < edges.size() && edges[j].first == edges[i].first) ++j;
            if (j - i == 1) {
                const uint32_t fe = edges[i].second, f = fe - fe % 3, e = fe % 3;
                const glm::dvec3 a = c.positions[c.indices[f + e]], b = c.positions[c.indices[f + (e + 1) % 3]],
                                 d = c.positions[c.indices[f + (e + 2) % 3]];
                // Outward in the face's plane: away from the opposite vertex.
                glm::dvec3 along = glm::normalize(b - a), out = (a - d) - along * glm::dot(a - d, along);
                glm::dvec2 h(out.x, out.z);
                if (glm::length(h) > 0) h = glm::normalize(h);
                g.boundary_out[o + c.indices[f + e]] += h;
                g.boundary_out[o + c.indices[f + (e + 1) % 3]] += h;
            }
            i = j;
        }
    }
    for (auto& d : g.boundary_out)
        if (glm::length(d) > 1e-9) d = glm::normalize(d);
    g.nb_start.assign(nv + 1, 0);
    g.tri_start.assign(nv + 1, 0);
    for (uint32_t v = 0; v < nv; ++v) {
        std::sort(nb[v].begin(), nb[v].end());
        nb[v].erase(std::unique(nb[v].begin(), nb[v].end()), nb[v].end());
        g.nb_start[v + 1] = g.nb_start[v] + uint32_t(nb[v].size());
        g.tri_start[v + 1] = g.tri_start[v] + uint32_t(vt[v].size());
    }
    g.nb.reserve(g.nb_start[nv]);
    g.tri.reserve(g.tri_start[nv]);
    for (uint32_t v = 0; v < nv; ++v) {
        g.nb.insert(g.nb.end(), nb[v].begin(), nb[v].end());
        g.tri.insert(g.tri.end(), vt[v].begin(), vt[v].end());
    }
    return g;
}

}  // namespace snowfx::plugin::cover
