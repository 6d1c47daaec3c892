// The closed snow prism of a covered surface. The covered triangles are
// those whose three vertices carry snow; where two covered fans touch at one
// vertex only (a "bowtie": two patches meeting at a corner), that vertex is
// given one copy per fan, so every vertex of the result has a single disk of
// triangles around it and every wall edge two faces. With a manifold,
// consistently oriented host (resample.cpp makes it so) the prism is then a
// closed, oriented 2-manifold.
#include "cover/cover_mesh.h"

#include "core/disjoint_sets.h"
#include "core/mesh.h"

#include <algorithm>
#include <unordered_map>

namespace snowfx::plugin::cover {
namespace {

uint64_t key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

// Corner ids of the kept triangles: corner (f, k) -> output vertex. One
// output vertex per (host vertex, fan of kept triangles around it).
std::vector<uint32_t> split_fans(const CoveredSurface& c, const std::vector<uint32_t>& kept, std::vector<uint32_t>& host_of) {
    const size_t nv = c.positions.size();
    std::vector<uint32_t> start(nv + 1, 0);
    for (uint32_t f : kept)
        for (int k = 0; k < 3; ++k) start[c.indices[3 * f + k] + 1]++;
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<uint32_t> corner(start[nv]), fill(start.begin(), start.end() - 1);
    for (uint32_t i = 0; i < kept.size(); ++i)
        for (int k = 0; k < 3; ++k) corner[fill[c.indices[3 * kept[i] + k]]++] = 3 * i + uint32_t(k);
    std::vector<uint32_t> out(3 * kept.size());
    core::DisjointSets fans;
    std::unordered_map<uint32_t, uint32_t> seen;
    for (size_t v = 0; v < nv; ++v) {
        const uint32_t b = start[v], e = start[v + 1];
        if (b == e) continue;
        // The fans of the corners at v: two kept triangles around v that
        // share a second vertex share an edge through v.
        fans.reset(e - b);
        seen.clear();
        for (uint32_t j = b; j < e; ++j) {
            const uint32_t f = kept[corner[j] / 3];
            for (int k = 0; k < 3; ++k) {
                const uint32_t o = c.indices[3 * f + k];
                if (o == v) continue;
                auto [it, fresh] = seen.emplace(o, j - b);
                if (!fresh) fans.unite(j - b, it->second);
            }
        }
        // One output vertex per fan, in the order of the fans' first corners.
        std::unordered_map<uint32_t, uint32_t> id;
        for (uint32_t j = b; j < e; ++j) {
            auto [it, fresh] = id.emplace(fans.find(j - b), uint32_t(host_of.size()));
            if (fresh) host_of.push_back(uint32_t(v));
            out[corner[j]] = it->second;
        }
    }
    return out;
}

// Each closed shell of the prism is turned so that it bounds its solid
// outward (signed volume > 0). The prism runs along the vertex normals, so a
// shell comes out inside out where its triangles wind against their vertices'
// normals: a few isolated patches on the folds of a scan (the dragon had
// three, of 8 to 24 faces). Volumes are summed about a point of the shell, so
// the sign holds far from the origin.
void orient_shells_outward(OutMesh& m) {
    core::DisjointSets shells;
    shells.reset(m.positions.size());
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3)
        shells.unite(m.indices[f], m.indices[f + 1]), shells.unite(m.indices[f], m.indices[f + 2]);
    std::unordered_map<uint32_t, std::pair<glm::dvec3, double>> volume;  // shell -> (reference point, 6 V)
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
        auto [it, fresh] = volume.emplace(shells.find(m.indices[f]), std::make_pair(glm::dvec3(m.positions[m.indices[f]]), 0.0));
        const glm::dvec3 o = it->second.first, a = glm::dvec3(m.positions[m.indices[f]]) - o,
                         b = glm::dvec3(m.positions[m.indices[f + 1]]) - o, c = glm::dvec3(m.positions[m.indices[f + 2]]) - o;
        it->second.second += glm::dot(a, glm::cross(b, c));
    }
    std::vector<uint8_t> flipped(m.positions.size(), 0);
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3)
        if (volume[shells.find(m.indices[f])].second < 0) {
            std::swap(m.indices[f + 1], m.indices[f + 2]);
            for (int k = 0; k < 3; ++k) flipped[m.indices[f + k]] = 1;
        }
    for (size_t v = 0; v < m.positions.size(); ++v)
        if (flipped[v]) m.normals[v] = -m.normals[v];
}

}  // namespace

OutMesh closed_cover_mesh(const CoveredSurface& c, double min_thickness, const std::vector<float>& sink, bool meet_host) {
    OutMesh out;
    out.name = "cover:" + c.name;
    out.material = "snow";
    out.source_object = int32_t(c.object_id);
    const size_t nf = c.indices.size() / 3;
    // A triangle is kept when its vertices carry snow, or some do and the
    // others lie inside a solid (a foot standing on the ground): there the
    // snow beside the foot is carried on into it, so the cover meets the
    // host instead of ending up to a spacing short of it; the part inside
    // the host is hidden by it. Those vertices take the largest thickness of
    // their covered neighbours in kept triangles.
    auto covered = [&](uint32_t v) { return c.thickness[v] > min_thickness; };
    auto inside = [&](uint32_t v) { return meet_host && !c.inside.empty() && c.inside[v]; };
    std::vector<double> thickness = c.thickness;
    std::vector<uint32_t> kept;
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t* t = &c.indices[3 * f];
        const int n_cov = covered(t[0]) + covered(t[1]) + covered(t[2]);
        const int n_in = (!covered(t[0]) && inside(t[0])) + (!covered(t[1]) && inside(t[1])) + (!covered(t[2]) && inside(t[2]));
        if (n_cov == 3 || (n_cov > 0 && n_cov + n_in == 3)) kept.push_back(uint32_t(f));
    }
    for (uint32_t f : kept)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = c.indices[3 * f + k];
            if (covered(v)) continue;
            for (int j = 0; j < 3; ++j) {
                const uint32_t w = c.indices[3 * f + j];
                if (covered(w)) thickness[v] = std::max(thickness[v], c.thickness[w]);
            }
        }
    std::vector<uint32_t> used;  // output vertex -> host vertex
    const std::vector<uint32_t> corner = split_fans(c, kept, used);
    const uint32_t n = uint32_t(used.size());
    // Vertices: [0, n) top, [n, 2n) bottom.
    out.positions.resize(2 * size_t(n));
    std::vector<float> depth(2 * size_t(n));
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t v = used[i];
        out.positions[i] = c.positions[v] + c.normals[v] * float(thickness[v]);
        out.positions[n + i] = c.positions[v] - c.normals[v] * (sink.empty() ? 0.0f : sink[v]);
        depth[i] = depth[n + i] = float(thickness[v]);
    }
    // Directed edges of the kept triangles: a boundary edge has no twin.
    std::unordered_map<uint64_t, int> directed;
    directed.reserve(3 * kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
        const uint32_t a = corner[3 * i], b = corner[3 * i + 1], d = corner[3 * i + 2];
        out.indices.insert(out.indices.end(), {a, b, d});
        out.indices.insert(out.indices.end(), {n + a, n + d, n + b});
        directed[key(a, b)]++, directed[key(b, d)]++, directed[key(d, a)]++;
    }
    for (size_t i = 0; i < kept.size(); ++i)
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = corner[3 * i + e], b = corner[3 * i + (e + 1) % 3];
            if (directed.count(key(b, a))) continue;
            // Top has a->b, bottom b'->a': the wall takes b->a on top and a'->b' on the bottom.
            out.indices.insert(out.indices.end(), {b, a, n + a});
            out.indices.insert(out.indices.end(), {b, n + a, n + b});
        }
    // Smooth normals on the top (the snow's visible side), host normals reversed below.
    out.normals.resize(out.positions.size());
    for (uint32_t i = 0; i < n; ++i) out.normals[n + i] = -c.normals[used[i]];
    {
        std::vector<uint32_t> top_tris;
        top_tris.reserve(3 * kept.size());
        for (size_t i = 0; i < kept.size(); ++i)
            top_tris.insert(top_tris.end(), {corner[3 * i], corner[3 * i + 1], corner[3 * i + 2]});
        auto tn = core::vertex_normals(out.positions, top_tris);
        for (uint32_t i = 0; i < n; ++i) out.normals[i] = glm::length(tn[i]) > 0 ? tn[i] : c.normals[used[i]];
    }
    orient_shells_outward(out);
    out.attributes.push_back({"snow_depth", 1, std::move(depth)});
    return out;
}

}  // namespace snowfx::plugin::cover
