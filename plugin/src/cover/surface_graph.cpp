// The surface graph, built in compressed rows: each triangle edge is written
// into both end vertices' rows (twice for an interior edge, once for a free
// boundary edge), rows are sorted and deduplicated in parallel, and the
// multiplicity left is what marks a free boundary.
#include "cover/surface_graph.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace snowfx::plugin::cover {

uint32_t SurfaceGraph::surface_of(uint32_t v) const {
    return uint32_t(std::upper_bound(offset.begin(), offset.end(), v) - offset.begin()) - 1;
}

namespace {

SurfaceGraph build(const std::vector<const CoveredSurface*>& list, bool full) {
    struct View {
        const std::vector<const CoveredSurface*>& l;
        size_t size() const { return l.size(); }
        const CoveredSurface& operator[](size_t i) const { return *l[i]; }
    } surfaces{list};
    SurfaceGraph g;
    uint32_t nv = 0;
    size_t nt = 0;
    for (size_t si = 0; si < surfaces.size(); ++si) {
        g.offset.push_back(nv);
        nv += uint32_t(surfaces[si].positions.size());
        nt += surfaces[si].indices.size() / 3;
    }
    g.tris.resize(3 * nt);
    {
        size_t t = 0;
        for (size_t si = 0; si < surfaces.size(); ++si)
            for (uint32_t i : surfaces[si].indices) g.tris[t++] = g.offset[si] + i;
    }
    // Rows with repeats: vertex a lists b once per triangle edge (a, b) or (b, a).
    std::vector<uint32_t> count(nv + 1, 0), tcount(nv + 1, 0);
    for (size_t k = 0; k < g.tris.size(); ++k) count[g.tris[k] + 1] += 2, tcount[g.tris[k] + 1]++;
    for (uint32_t v = 0; v < nv; ++v) count[v + 1] += count[v], tcount[v + 1] += tcount[v];
    std::vector<uint32_t> raw(count[nv]), fill(count.begin(), count.end() - 1);
    std::vector<uint32_t> tfill(tcount.begin(), tcount.end() - 1);
    if (full) g.tri_start = std::move(tcount), g.tri.resize(g.tri_start[nv]);
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* v = &g.tris[3 * t];
        for (int e = 0; e < 3; ++e) {
            raw[fill[v[e]]++] = v[(e + 1) % 3];
            raw[fill[v[e]]++] = v[(e + 2) % 3];
            if (full) g.tri[tfill[v[e]]++] = uint32_t(t);
        }
    }
    // Sort and count repeats per row (each row is small).
    std::vector<uint32_t> unique_count(nv + 1, 0);
    std::vector<uint8_t> once(raw.size(), 0);  // per unique entry (stored at the row's front): a free edge
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, nv, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
        for (uint32_t v = r.begin(); v != r.end(); ++v) {
            uint32_t* b = raw.data() + count[v];
            uint32_t* e = raw.data() + count[v + 1];
            std::sort(b, e);
            uint32_t n = 0;
            for (uint32_t* p = b; p != e;) {
                uint32_t* q = p;
                while (q != e && *q == *p) ++q;
                once[count[v] + n] = (q - p) == 1;
                b[n++] = *p;
                p = q;
            }
            unique_count[v + 1] = n;
        }
    });
    g.nb_start.assign(nv + 1, 0);
    for (uint32_t v = 0; v < nv; ++v) g.nb_start[v + 1] = g.nb_start[v] + unique_count[v + 1];
    g.nb.resize(g.nb_start[nv]);
    std::vector<uint8_t> free_edge(g.nb.size());
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, nv, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
        for (uint32_t v = r.begin(); v != r.end(); ++v)
            for (uint32_t k = 0; k < unique_count[v + 1]; ++k) {
                g.nb[g.nb_start[v] + k] = raw[count[v] + k];
                free_edge[g.nb_start[v] + k] = once[count[v] + k];
            }
    });
    if (!full) return g;
    // Outward horizontal direction at free-boundary vertices: away from the
    // opposite vertex of each free edge's triangle, in the triangle's plane.
    g.boundary_out.assign(nv, glm::dvec2(0));
    auto is_free = [&](uint32_t a, uint32_t b) {
        auto it = std::lower_bound(g.nb.begin() + g.nb_start[a], g.nb.begin() + g.nb_start[a + 1], b);
        return free_edge[size_t(it - g.nb.begin())] != 0;
    };
    std::vector<glm::dvec3> pos(nv);
    for (size_t si = 0; si < surfaces.size(); ++si) {
        const auto& p = surfaces[si].positions;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, p.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t v = r.begin(); v != r.end(); ++v) pos[g.offset[si] + v] = p[v];
        });
    }
    // Per vertex, over its triangles in triangle order and their edges in
    // edge order: the sums of a loop over all triangles scattering to both
    // ends of each free edge, term for term, in parallel.
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, nv, 4096), [&](const tbb::blocked_range<uint32_t>& r) {
        for (uint32_t u = r.begin(); u != r.end(); ++u) {
            glm::dvec2 sum(0);
            for (uint32_t k = g.tri_start[u]; k < g.tri_start[u + 1]; ++k) {
                if (k > g.tri_start[u] && g.tri[k] == g.tri[k - 1]) continue;  // a triangle listing u twice
                const uint32_t* v = &g.tris[3 * size_t(g.tri[k])];
                for (int e = 0; e < 3; ++e) {
                    const uint32_t a = v[e], b = v[(e + 1) % 3], d = v[(e + 2) % 3];
                    if ((a != u && b != u) || !is_free(a, b)) continue;
                    const glm::dvec3 along = glm::normalize(pos[b] - pos[a]), out = (pos[a] - pos[d]) - along * glm::dot(pos[a] - pos[d], along);
                    glm::dvec2 h(out.x, out.z);
                    if (glm::length(h) > 0) h = glm::normalize(h);
                    if (a == u) sum += h;
                    if (b == u) sum += h;
                }
            }
            g.boundary_out[u] = glm::length(sum) > 1e-9 ? glm::normalize(sum) : sum;
        }
    });
    g.free_edge = std::move(free_edge);
    return g;
}

}  // namespace

SurfaceGraph build_graph(const std::vector<CoveredSurface>& surfaces) {
    std::vector<const CoveredSurface*> l;
    for (const auto& c : surfaces) l.push_back(&c);
    return build(l, true);
}

SurfaceGraph build_graph(const CoveredSurface& surface) { return build({&surface}, true); }

SurfaceGraph build_neighbours(const CoveredSurface& surface) { return build({&surface}, false); }

}  // namespace snowfx::plugin::cover
