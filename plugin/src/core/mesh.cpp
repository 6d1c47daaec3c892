#include "core/mesh.h"

#include "core/disjoint_sets.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace snowfx::plugin::core {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(a) << 32) | b;
}

}  // namespace

std::vector<glm::vec3> vertex_normals(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& ix) {
    std::vector<glm::dvec3> acc(p.size(), glm::dvec3(0));
    for (size_t f = 0; f + 2 < ix.size(); f += 3) {
        glm::dvec3 a = p[ix[f]], b = p[ix[f + 1]], c = p[ix[f + 2]];
        glm::dvec3 n = glm::cross(b - a, c - a);
        acc[ix[f]] += n, acc[ix[f + 1]] += n, acc[ix[f + 2]] += n;
    }
    std::vector<glm::vec3> out(p.size());
    for (size_t i = 0; i < p.size(); ++i) {
        double len = glm::length(acc[i]);
        out[i] = len > 0 ? glm::vec3(acc[i] / len) : glm::vec3(0);
    }
    return out;
}

void weld_exact(TriMesh& m) {
    // Equal positions (0 and -0 equal, as ==), first occurrence kept, in
    // input order: an open-addressing hash table of kept vertex ids (a
    // std::map cost the 437k-vertex dragon 0.5 s).
    auto bits = [](float x) {
        uint32_t u;
        x = x == 0 ? 0.0f : x;
        std::memcpy(&u, &x, sizeof u);
        return uint64_t(u);
    };
    auto hash = [&](const glm::vec3& q) {
        uint64_t h = (bits(q.x) * 0x9E3779B97F4A7C15ull) ^ (bits(q.y) * 0xC2B2AE3D27D4EB4Full) ^ (bits(q.z) * 0x165667B19E3779F9ull);
        return h ^ (h >> 29);
    };
    size_t cap = 16;
    while (cap < 2 * m.positions.size()) cap *= 2;
    constexpr uint32_t kEmpty = UINT32_MAX;
    std::vector<uint32_t> table(cap, kEmpty);
    std::vector<uint32_t> remap(m.positions.size());
    std::vector<glm::vec3> pos;
    pos.reserve(m.positions.size());
    std::vector<std::vector<float>> ch(m.channels.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3& q = m.positions[i];
        size_t slot = hash(q) & (cap - 1);
        while (table[slot] != kEmpty && !(pos[table[slot]] == q)) slot = (slot + 1) & (cap - 1);
        if (table[slot] == kEmpty) {
            table[slot] = uint32_t(pos.size());
            pos.push_back(q);
            for (size_t c = 0; c < ch.size(); ++c) ch[c].push_back(m.channels[c][i]);
        }
        remap[i] = table[slot];
    }
    std::vector<uint32_t> ix;
    ix.reserve(m.indices.size());
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
        uint32_t a = remap[m.indices[f]], b = remap[m.indices[f + 1]], c = remap[m.indices[f + 2]];
        if (a == b || b == c || a == c) continue;
        ix.insert(ix.end(), {a, b, c});
    }
    m.positions = std::move(pos);
    m.indices = std::move(ix);
    m.channels = std::move(ch);
}

int subdivide_to_edge_length(TriMesh& m, float max_edge, size_t max_vertices, const std::function<void()>& poll) {
    if (!(max_edge > 0)) return 0;
    const float max2 = max_edge * max_edge;
    int passes = 0;
    auto check = [&](size_t f) {
        if (poll && (f & ((size_t(1) << 20) - 1)) < 3) poll();
    };
    for (;;) {
        // Mark the edges to split, in triangle order (deterministic ids).
        std::unordered_map<uint64_t, uint32_t> mid;
        std::vector<std::pair<uint32_t, uint32_t>> splits;
        for (size_t f = 0; f < m.indices.size(); f += 3)
            for (int e = 0; e < 3; ++e) {
                if (e == 0) check(f);
                uint32_t a = m.indices[f + e], b = m.indices[f + (e + 1) % 3];
                glm::vec3 d = m.positions[a] - m.positions[b];
                if (glm::dot(d, d) <= max2) continue;
                if (mid.emplace(edge_key(a, b), 0).second) splits.push_back({a, b});
            }
        if (splits.empty() || m.positions.size() + splits.size() > max_vertices) return passes;
        for (auto [a, b] : splits) {
            uint32_t id = static_cast<uint32_t>(m.positions.size());
            mid[edge_key(a, b)] = id;
            m.positions.push_back(0.5f * (m.positions[a] + m.positions[b]));
            for (auto& c : m.channels) c.push_back(0.5f * (c[a] + c[b]));
        }
        std::vector<uint32_t> out;
        out.reserve(m.indices.size() * 2);
        for (size_t f = 0; f < m.indices.size(); f += 3) {
            check(f);
            uint32_t v[3] = {m.indices[f], m.indices[f + 1], m.indices[f + 2]};
            int64_t mids[3];
            int count = 0;
            for (int e = 0; e < 3; ++e) {
                // Only long edges were split: a short one needs no look-up.
                const glm::vec3 d = m.positions[v[e]] - m.positions[v[(e + 1) % 3]];
                mids[e] = -1;
                if (glm::dot(d, d) <= max2) continue;
                mids[e] = int64_t(mid.at(edge_key(v[e], v[(e + 1) % 3])));
                count += 1;
            }
            auto tri = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
            if (count == 0) {
                tri(v[0], v[1], v[2]);
            } else if (count == 3) {
                uint32_t m0 = uint32_t(mids[0]), m1 = uint32_t(mids[1]), m2 = uint32_t(mids[2]);
                tri(v[0], m0, m2), tri(m0, v[1], m1), tri(m2, m1, v[2]), tri(m0, m1, m2);
            } else if (count == 1) {
                int e = mids[0] >= 0 ? 0 : mids[1] >= 0 ? 1 : 2;
                uint32_t a = v[e], b = v[(e + 1) % 3], c = v[(e + 2) % 3], mm = uint32_t(mids[e]);
                tri(a, mm, c), tri(mm, b, c);
            } else {
                // Two split edges: rotate so the unsplit one is (c, a).
                int e = mids[0] < 0 ? 1 : mids[1] < 0 ? 2 : 0;  // first split edge after the unsplit one
                uint32_t a = v[e], b = v[(e + 1) % 3], c = v[(e + 2) % 3];
                uint32_t mab = uint32_t(mids[e]), mbc = uint32_t(mids[(e + 1) % 3]);
                tri(mab, b, mbc);
                // Quad a, mab, mbc, c: split along its shorter diagonal.
                float d1 = glm::length(m.positions[a] - m.positions[mbc]);
                float d2 = glm::length(m.positions[mab] - m.positions[c]);
                if (d1 <= d2) tri(a, mab, mbc), tri(a, mbc, c);
                else tri(a, mab, c), tri(mab, mbc, c);
            }
        }
        m.indices = std::move(out);
        ++passes;
    }
}

std::vector<double> vertex_areas(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& ix) {
    std::vector<double> area(p.size(), 0.0);
    for (size_t f = 0; f + 2 < ix.size(); f += 3) {
        glm::dvec3 a = p[ix[f]], b = p[ix[f + 1]], c = p[ix[f + 2]];
        double t = 0.5 * glm::length(glm::cross(b - a, c - a)) / 3.0;
        area[ix[f]] += t, area[ix[f + 1]] += t, area[ix[f + 2]] += t;
    }
    return area;
}

ClosedMeshReport check_closed_mesh(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& ix) {
    ClosedMeshReport r;
    // Directed edge counts per undirected edge.
    std::unordered_map<uint64_t, std::pair<int, int>> edges;  // (a<b: count a->b, count b->a)
    for (size_t f = 0; f + 2 < ix.size(); f += 3) {
        uint32_t v[3] = {ix[f], ix[f + 1], ix[f + 2]};
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) ++r.degenerate_triangles;
        for (int e = 0; e < 3; ++e) {
            uint32_t a = v[e], b = v[(e + 1) % 3];
            auto& c = edges[edge_key(a, b)];
            (a < b ? c.first : c.second)++;
        }
        glm::dvec3 a = p[v[0]], b = p[v[1]], c = p[v[2]];
        r.volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    for (auto& [k, c] : edges) {
        int n = c.first + c.second;
        if (n == 1) ++r.boundary_edges;
        else if (n > 2) ++r.nonmanifold_edges;
        else if (c.first != 1) ++r.misoriented_edges;
    }
    // Vertex manifoldness: the triangles around a vertex, linked through
    // shared edges, must form a single fan.
    std::vector<std::vector<uint32_t>> vtris(p.size());
    for (size_t f = 0; f + 2 < ix.size(); f += 3)
        for (int e = 0; e < 3; ++e) vtris[ix[f + e]].push_back(static_cast<uint32_t>(f / 3));
    DisjointSets fans;
    for (size_t v = 0; v < p.size(); ++v) {
        const auto& tris = vtris[v];
        if (tris.size() < 2) continue;
        // The fans around v: two triangles are linked if they share an edge through v.
        fans.reset(tris.size());
        std::unordered_map<uint32_t, uint32_t> other_first;  // other vertex -> fan index seen
        for (uint32_t i = 0; i < tris.size(); ++i) {
            size_t f = size_t(tris[i]) * 3;
            for (int e = 0; e < 3; ++e) {
                uint32_t o = ix[f + e];
                if (o == v) continue;
                auto [it, ins] = other_first.emplace(o, i);
                if (!ins) fans.unite(i, it->second);
            }
        }
        if (fans.sets() > 1) ++r.nonmanifold_vertices;
    }
    return r;
}

}  // namespace snowfx::plugin::core
