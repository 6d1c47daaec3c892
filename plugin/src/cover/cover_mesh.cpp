#include "cover/cover_mesh.h"

#include "core/mesh.h"

#include <unordered_map>

namespace snowfx::plugin::cover {

OutMesh closed_cover_mesh(const CoveredSurface& c, double min_thickness, const std::vector<float>& sink) {
    OutMesh out;
    out.name = "cover:" + c.name;
    out.material = "snow";
    out.source_object = int32_t(c.object_id);
    const size_t nf = c.indices.size() / 3;
    std::vector<char> keep(nf, 0);
    std::vector<int64_t> remap(c.positions.size(), -1);
    std::vector<uint32_t> used;
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t* t = &c.indices[3 * f];
        keep[f] = c.thickness[t[0]] > min_thickness && c.thickness[t[1]] > min_thickness &&
                  c.thickness[t[2]] > min_thickness;
        if (!keep[f]) continue;
        for (int k = 0; k < 3; ++k)
            if (remap[t[k]] < 0) remap[t[k]] = int64_t(used.size()), used.push_back(t[k]);
    }
    const uint32_t n = uint32_t(used.size());
    // Vertices: [0, n) top, [n, 2n) bottom.
    out.positions.resize(2 * size_t(n));
    std::vector<float> depth(2 * size_t(n));
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t v = used[i];
        out.positions[i] = c.positions[v] + c.normals[v] * float(c.thickness[v]);
        out.positions[n + i] = c.positions[v] - c.normals[v] * (sink.empty() ? 0.0f : sink[v]);
        depth[i] = depth[n + i] = float(c.thickness[v]);
    }
    // Directed edges of the kept triangles: a boundary edge has no twin.
    std::unordered_map<uint64_t, int> directed;
    auto key = [](uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; };
    for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        uint32_t a = uint32_t(remap[c.indices[3 * f]]), b = uint32_t(remap[c.indices[3 * f + 1]]),
                 d = uint32_t(remap[c.indices[3 * f + 2]]);
        out.indices.insert(out.indices.end(), {a, b, d});
        out.indices.insert(out.indices.end(), {n + a, n + d, n + b});
        directed[key(a, b)]++, directed[key(b, d)]++, directed[key(d, a)]++;
    }
    for (size_t f = 0; f < nf; ++f) {
        if (!keep[f]) continue;
        for (int e = 0; e < 3; ++e) {
            uint32_t a = uint32_t(remap[c.indices[3 * f + e]]), b = uint32_t(remap[c.indices[3 * f + (e + 1) % 3]]);
            if (directed.count(key(b, a))) continue;
            // Top has a->b, bottom b'->a': the wall takes b->a on top and a'->b' on the bottom.
            out.indices.insert(out.indices.end(), {b, a, n + a});
            out.indices.insert(out.indices.end(), {b, n + a, n + b});
        }
    }
    // Smooth normals on the top (the snow's visible side), host normals reversed below.
    out.normals.resize(out.positions.size());
    for (uint32_t i = 0; i < n; ++i) out.normals[n + i] = -c.normals[used[i]];
    {
        std::vector<uint32_t> top_tris;
        for (size_t f = 0; f < out.indices.size(); f += 3)
            if (out.indices[f] < n && out.indices[f + 1] < n && out.indices[f + 2] < n)
                top_tris.insert(top_tris.end(), {out.indices[f], out.indices[f + 1], out.indices[f + 2]});
        auto tn = core::vertex_normals(out.positions, top_tris);
        for (uint32_t i = 0; i < n; ++i) out.normals[i] = glm::length(tn[i]) > 0 ? tn[i] : c.normals[used[i]];
    }
    out.attributes.push_back({"snow_depth", 1, std::move(depth)});
    return out;
}

}  // namespace snowfx::plugin::cover
