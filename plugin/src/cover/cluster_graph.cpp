#include "cover/cluster_graph.h"

#include "cover/surface_graph.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

namespace snowfx::plugin::cover {

double retention_radius(const CoverSettings& s, double spacing) {
    // The cohesion length L = top_smoothing * depth (half the depth by
    // default): a patch about the depth across, the scale the layer bridges
    // (docs/cover-stability.md, "Retention at the depth scale").
    return std::max(0.5 * spacing, s.cohesion * s.depth);
}

ClusterGraph build_clusters(const std::vector<CoveredSurface>& surfaces, double radius) {
    ClusterGraph g;
    const SurfaceGraph fine = build_graph(surfaces);
    g.offset = fine.offset;
    const uint32_t nv = uint32_t(fine.nb_start.size() - 1);
    std::vector<glm::vec3> p(nv), sup(nv), nrm(nv);
    std::vector<double> a(nv);
    std::vector<uint8_t> open(nv);  // under open sky and unmasked: snow can fall on it
    for (size_t si = 0; si < surfaces.size(); ++si)
        for (size_t v = 0; v < surfaces[si].positions.size(); ++v) {
            const uint32_t i = fine.offset[si] + uint32_t(v);
            p[i] = surfaces[si].positions[v], sup[i] = surfaces[si].support[v], nrm[i] = surfaces[si].normals[v];
            a[i] = surfaces[si].area[v];
            open[i] = surfaces[si].exposure[v] > 0 && surfaces[si].mask[v] > 0;
        }
    // Grow nodes from seeds in index order (deterministic).
    constexpr uint32_t kNone = UINT32_MAX;
    g.node_of.assign(nv, kNone);
    // Members lie within r of their seed (the settling tolerance assumes it).
    // A vertex exactly r away joins or not by float rounding: covers of the
    // same host placed by different transforms can differ by one patch's
    // redistribution (tests/blender: 3.3e-5 m on a 4 cm layer).
    const float r2 = float(radius * radius);
    std::vector<uint32_t> members;
    std::vector<uint32_t> start{0};
    std::deque<uint32_t> q;
    for (uint32_t seed = 0; seed < nv; ++seed) {
        if (g.node_of[seed] != kNone) continue;
        const uint32_t id = uint32_t(start.size() - 1);
        g.node_of[seed] = id;
        members.push_back(seed);
        q.push_back(seed);
        while (!q.empty()) {
            const uint32_t u = q.front();
            q.pop_front();
            for (uint32_t k = fine.nb_start[u]; k < fine.nb_start[u + 1]; ++k) {
                const uint32_t w = fine.nb[k];
                if (g.node_of[w] != kNone) continue;
                const glm::vec3 d = p[w] - p[seed];
                // A node does not cross the drip line (open sky to fully blocked) or
                // a mask's edge: snow spread over it would reach under the shelter.
                if (glm::dot(d, d) > r2 || glm::dot(sup[w], sup[seed]) < 0.5f || open[w] != open[seed]) continue;
                g.node_of[w] = id;
                members.push_back(w);
                q.push_back(w);
            }
        }
        start.push_back(uint32_t(members.size()));
    }
    g.member_start = std::move(start);
    g.member = std::move(members);
    const size_t nn = g.member_start.size() - 1;
    g.surface.resize(nn), g.rep.resize(nn), g.centroid.resize(nn), g.area.resize(nn);
    g.spill.resize(nn), g.support.resize(nn), g.normal.resize(nn), g.boundary_out.assign(nn, glm::dvec2(0));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nn, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t n = r.begin(); n != r.end(); ++n) {
            glm::dvec3 c(0), s(0), m(0);
            glm::dvec2 out(0);
            double area = 0;
            for (uint32_t k = g.member_start[n]; k < g.member_start[n + 1]; ++k) {
                const uint32_t v = g.member[k];
                const double w = std::max(a[v], 1e-30);
                c += w * glm::dvec3(p[v]), s += a[v] * glm::dvec3(sup[v]), m += a[v] * glm::dvec3(nrm[v]);
                area += a[v];
                out += fine.boundary_out[v];
            }
            double wsum = 0;
            for (uint32_t k = g.member_start[n]; k < g.member_start[n + 1]; ++k) wsum += std::max(a[g.member[k]], 1e-30);
            c /= wsum;
            g.centroid[n] = glm::vec3(c);
            g.area[n] = area;
            g.support[n] = glm::length(s) > 0 ? glm::vec3(glm::normalize(s)) : sup[g.member[g.member_start[n]]];
            g.normal[n] = glm::length(m) > 0 ? glm::vec3(glm::normalize(m)) : nrm[g.member[g.member_start[n]]];
            if (glm::length(out) > 1e-9) g.boundary_out[n] = glm::normalize(out);
            uint32_t best = g.member[g.member_start[n]];
            double bd = 1e300;
            for (uint32_t k = g.member_start[n]; k < g.member_start[n + 1]; ++k) {
                const double d = glm::length(glm::dvec3(p[g.member[k]]) - c);
                if (d < bd) bd = d, best = g.member[k];
            }
            g.rep[n] = best;
            uint32_t spill = best;
            bool rim = false;
            for (uint32_t k = g.member_start[n]; k < g.member_start[n + 1]; ++k) {
                const uint32_t v = g.member[k];
                bool entry = false;
                for (uint32_t e = fine.nb_start[v]; e < fine.nb_start[v + 1] && !entry; ++e) {
                    const uint32_t w = fine.nb[e];
                    entry = g.node_of[w] != n && sup[w].y > kFacesUp;
                }
                if (entry && (!rim || p[v].y > p[spill].y || (p[v].y == p[spill].y && v < spill))) spill = v, rim = true;
            }
            g.spill[n] = spill;
            g.surface[n] = fine.surface_of(best);
        }
    });
    // Node neighbours: nodes joined by a fine edge (distances between their
    // representative vertices, the points the settling measures heights at).
    std::vector<std::vector<uint32_t>> nb(nn);
    for (uint32_t v = 0; v < nv; ++v)
        for (uint32_t k = fine.nb_start[v]; k < fine.nb_start[v + 1]; ++k) {
            const uint32_t x = g.node_of[v], y = g.node_of[fine.nb[k]];
            if (x != y) nb[x].push_back(y);
        }
    g.nb_start.assign(nn + 1, 0);
    for (size_t n = 0; n < nn; ++n) {
        std::sort(nb[n].begin(), nb[n].end());
        nb[n].erase(std::unique(nb[n].begin(), nb[n].end()), nb[n].end());
        g.nb_start[n + 1] = g.nb_start[n] + uint32_t(nb[n].size());
    }
    g.nb.reserve(g.nb_start[nn]);
    for (auto& l : nb) g.nb.insert(g.nb.end(), l.begin(), l.end());
    g.hdist.resize(g.nb.size()), g.dist.resize(g.nb.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nn, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t n = r.begin(); n != r.end(); ++n)
            for (uint32_t k = g.nb_start[n]; k < g.nb_start[n + 1]; ++k) {
                const glm::dvec3 d = glm::dvec3(p[g.rep[g.nb[k]]]) - glm::dvec3(p[g.rep[n]]);
                g.hdist[k] = float(std::hypot(d.x, d.z));
                g.dist[k] = float(std::max(glm::length(d), 1e-9));
            }
    });
    // Node triangles: fine triangles over three distinct nodes, each once (the
    // first one's orientation).
    std::vector<std::array<uint32_t, 4>> keyed;  // sorted triple + first index
    for (size_t t = 0; t + 2 < fine.tris.size(); t += 3) {
        const uint32_t x = g.node_of[fine.tris[t]], y = g.node_of[fine.tris[t + 1]], z = g.node_of[fine.tris[t + 2]];
        if (x == y || y == z || x == z) continue;
        std::array<uint32_t, 3> s3{x, y, z};
        std::sort(s3.begin(), s3.end());
        keyed.push_back({s3[0], s3[1], s3[2], uint32_t(t)});
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<uint32_t> first;
    for (size_t i = 0; i < keyed.size(); ++i)
        if (i == 0 || keyed[i][0] != keyed[i - 1][0] || keyed[i][1] != keyed[i - 1][1] || keyed[i][2] != keyed[i - 1][2])
            first.push_back(keyed[i][3]);
    std::sort(first.begin(), first.end());  // back in mesh order
    for (uint32_t t : first)
        for (int k = 0; k < 3; ++k) g.tris.push_back(g.node_of[fine.tris[t + k]]);
    g.tri_start.assign(nn + 1, 0);
    for (uint32_t n : g.tris) g.tri_start[n + 1]++;
    for (size_t n = 0; n < nn; ++n) g.tri_start[n + 1] += g.tri_start[n];
    g.tri.resize(g.tris.size());
    std::vector<uint32_t> fill(g.tri_start.begin(), g.tri_start.end() - 1);
    for (size_t t = 0; t < g.tris.size(); ++t) g.tri[fill[g.tris[t]]++] = uint32_t(t / 3);
    return g;
}

}  // namespace snowfx::plugin::cover
