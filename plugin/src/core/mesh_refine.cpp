// Graded refinement by longest-edge bisection and the repair of zero-area
// triangles (mesh.h).
//
// Longest-edge bisection (Rivara 1984): a triangle that must be split is
// always split across its longest edge first, and a neighbour that shares a
// split edge which is not its own longest has its longest edge split too
// (the closure), so the mesh stays conforming and no angle shrinks below half
// the smallest angle of the input, however many times the size changes.
// Red-green splitting (subdivide_to_edge_length) is kept for uniform
// refinement, where every triangle is split alike.
#include "core/mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace snowfx::plugin::core {
namespace {

uint64_t undirected(uint32_t a, uint32_t b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(a) << 32) | b;
}
uint64_t directed(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

// Local index (0..2) of triangle f's longest edge (v_i, v_i+1); ties by key.
int longest_edge(const TriMesh& m, size_t f) {
    int best = 0;
    float best_len = -1;
    uint64_t best_key = 0;
    for (int e = 0; e < 3; ++e) {
        const uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
        const glm::vec3 d = m.positions[a] - m.positions[b];
        const float len = glm::dot(d, d);
        const uint64_t k = undirected(a, b);
        if (len > best_len || (len == best_len && k < best_key)) best = e, best_len = len, best_key = k;
    }
    return best;
}

}  // namespace

int refine_longest_edge(TriMesh& m, const std::function<float(const glm::vec3&)>& max_edge, size_t max_vertices) {
    int passes = 0;
    for (;;) {
        const size_t nf = m.indices.size() / 3;
        std::vector<int> lng(nf);
        std::unordered_map<uint64_t, uint32_t> mid;  // marked edges -> midpoint (UINT32_MAX until made)
        for (size_t f = 0; f < nf; ++f) {
            lng[f] = longest_edge(m, f);
            bool split = false;
            for (int e = 0; e < 3 && !split; ++e) {
                const uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
                const glm::vec3 d = m.positions[a] - m.positions[b];
                const float lim = max_edge(0.5f * (m.positions[a] + m.positions[b]));
                split = glm::dot(d, d) > lim * lim;
            }
            if (split)
                mid.emplace(undirected(m.indices[3 * f + lng[f]], m.indices[3 * f + (lng[f] + 1) % 3]), UINT32_MAX);
        }
        if (mid.empty()) return passes;
        // Closure: a triangle with a split edge has its longest edge split too.
        for (bool changed = true; changed;) {
            changed = false;
            for (size_t f = 0; f < nf; ++f) {
                const uint32_t* t = &m.indices[3 * f];
                const uint64_t lk = undirected(t[lng[f]], t[(lng[f] + 1) % 3]);
                if (mid.count(lk)) continue;
                for (int e = 0; e < 3; ++e)
                    if (mid.count(undirected(t[e], t[(e + 1) % 3]))) {
                        mid.emplace(lk, UINT32_MAX);
                        changed = true;
                        break;
                    }
            }
        }
        if (m.positions.size() + mid.size() > max_vertices) return passes;
        // Midpoints in triangle order (deterministic ids).
        for (size_t f = 0; f < nf; ++f)
            for (int e = 0; e < 3; ++e) {
                const uint32_t a = m.indices[3 * f + e], b = m.indices[3 * f + (e + 1) % 3];
                auto it = mid.find(undirected(a, b));
                if (it == mid.end() || it->second != UINT32_MAX) continue;
                it->second = uint32_t(m.positions.size());
                m.positions.push_back(0.5f * (m.positions[a] + m.positions[b]));
                for (auto& c : m.channels) c.push_back(0.5f * (c[a] + c[b]));
            }
        std::vector<uint32_t> out;
        out.reserve(m.indices.size() * 2);
        auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
        for (size_t f = 0; f < nf; ++f) {
            const uint32_t* t = &m.indices[3 * f];
            // Rotate so the longest edge is (A, B).
            const uint32_t A = t[lng[f]], B = t[(lng[f] + 1) % 3], C = t[(lng[f] + 2) % 3];
            auto im = mid.find(undirected(A, B));
            if (im == mid.end()) {
                tri(A, B, C);
                continue;
            }
            const uint32_t M = im->second;
            auto in = mid.find(undirected(B, C)), ip = mid.find(undirected(C, A));
            if (in != mid.end()) tri(M, B, in->second), tri(M, in->second, C);
            else tri(M, B, C);
            if (ip != mid.end()) tri(A, M, ip->second), tri(ip->second, M, C);
            else tri(A, M, C);
        }
        m.indices = std::move(out);
        ++passes;
    }
}

size_t repair_degenerate(TriMesh& m, double height) {
    size_t repaired = 0;
    for (int pass = 0; pass < 8; ++pass) {
        const size_t nf = m.indices.size() / 3;
        auto degenerate = [&](size_t f) {
            const uint32_t* t = &m.indices[3 * f];
            const glm::dvec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
            const double l2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
            return !(glm::length(glm::cross(b - a, c - a)) > height * l2);
        };
        std::vector<size_t> bad;
        for (size_t f = 0; f < nf; ++f)
            if (degenerate(f)) bad.push_back(f);
        if (bad.empty()) break;
        std::unordered_map<uint64_t, uint32_t> by_edge;  // directed edge -> triangle
        std::vector<std::vector<uint32_t>> around(m.positions.size());
        for (size_t f = 0; f < nf; ++f)
            for (int e = 0; e < 3; ++e) {
                by_edge[directed(m.indices[3 * f + e], m.indices[3 * f + (e + 1) % 3])] = uint32_t(f);
                around[m.indices[3 * f + e]].push_back(uint32_t(f));
            }
        std::vector<uint8_t> touched(nf, 0), dead(nf, 0);
        auto neighbours = [&](uint32_t v) {
            std::unordered_set<uint32_t> s;
            for (uint32_t f : around[v])
                if (!dead[f])
                    for (int k = 0; k < 3; ++k) s.insert(m.indices[3 * f + k]);
            s.erase(v);
            return s;
        };
        for (size_t f : bad) {
            if (touched[f] || dead[f]) continue;
            uint32_t* t = &m.indices[3 * f];
            const int L = longest_edge(m, f);
            const uint32_t x = t[L], y = t[(L + 1) % 3], z = t[(L + 2) % 3];
            double shortest = 1e300;
            int S = 0;
            for (int e = 0; e < 3; ++e) {
                const double len = glm::length(glm::dvec3(m.positions[t[e]]) - glm::dvec3(m.positions[t[(e + 1) % 3]]));
                if (len < shortest) shortest = len, S = e;
            }
            const double longest = glm::length(glm::dvec3(m.positions[x]) - glm::dvec3(m.positions[y]));
            if (shortest <= 1e-3 * longest) {
                // A needle: collapse its shortest edge (u keeps, v goes) when the
                // link condition holds (their common neighbours are exactly the
                // apexes of the triangles on the edge), so no edge gets three faces.
                const uint32_t u = std::min(t[S], t[(S + 1) % 3]), v = std::max(t[S], t[(S + 1) % 3]);
                std::unordered_set<uint32_t> nu = neighbours(u), nv = neighbours(v), apex;
                for (uint32_t g : around[u])
                    if (!dead[g]) {
                        const uint32_t* q = &m.indices[3 * g];
                        if ((q[0] == v || q[1] == v || q[2] == v))
                            for (int k = 0; k < 3; ++k)
                                if (q[k] != u && q[k] != v) apex.insert(q[k]);
                    }
                size_t common = 0;
                bool ok = true;
                for (uint32_t w : nu)
                    if (nv.count(w)) ++common, ok &= apex.count(w) > 0;
                bool busy = false;
                for (uint32_t g : around[u]) busy |= touched[g] != 0;
                for (uint32_t g : around[v]) busy |= touched[g] != 0;
                if (!ok || common != apex.size() || busy) continue;
                for (uint32_t g : around[v]) {
                    if (dead[g]) continue;
                    uint32_t* q = &m.indices[3 * g];
                    for (int k = 0; k < 3; ++k)
                        if (q[k] == v) q[k] = u;
                    touched[g] = 1;
                    if (q[0] == q[1] || q[1] == q[2] || q[0] == q[2]) dead[g] = 1;
                }
                for (uint32_t g : around[u]) touched[g] = 1;
                ++repaired;
                continue;
            }
            // A cap: z lies on edge (x, y). Flip (x, y) with the triangle across
            // it, (y, x, d): (x, d, z) and (d, y, z) cover the same ground.
            auto it = by_edge.find(directed(y, x));
            if (it == by_edge.end()) {  // on a free boundary: dropping it leaves (x, z), (z, y) as the edge
                dead[f] = touched[f] = 1;
                ++repaired;
                continue;
            }
            const uint32_t g = it->second;
            if (touched[g] || dead[g]) continue;
            uint32_t* q = &m.indices[3 * g];
            uint32_t d = q[0] + q[1] + q[2] - x - y;
            if (neighbours(z).count(d)) continue;  // the new edge exists already
            t[0] = x, t[1] = d, t[2] = z;
            q[0] = d, q[1] = y, q[2] = z;
            touched[f] = touched[g] = 1;
            ++repaired;
        }
        std::vector<uint32_t> out;
        out.reserve(m.indices.size());
        for (size_t f = 0; f < nf; ++f)
            if (!dead[f]) out.insert(out.end(), {m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]});
        m.indices = std::move(out);
    }
    return repaired;
}

}  // namespace snowfx::plugin::core
