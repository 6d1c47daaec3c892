// Binary little-endian PLY export with every per-vertex attribute. A mesh
// without triangles (sphere points: x y z radius) is written as the vertex
// element alone.
#include "scene/mesh_io.h"

#include <cstring>

namespace snowfx {

namespace {
template <typename T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    uint16_t probe = 1;
    if (*reinterpret_cast<unsigned char*>(&probe) != 1)  // big-endian host
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    out.append(b, sizeof(T));
}

std::vector<std::string> attribute_columns(const VertexAttribute& a) {
    if (a.components == 1) return {a.name};
    if (a.name == "color" && a.components == 3) return {"red", "green", "blue"};
    std::vector<std::string> c;
    for (uint32_t k = 0; k < a.components; ++k) c.push_back(a.name + "_" + std::to_string(k));
    return c;
}
}  // namespace

std::string format_ply_binary(const TriangleMesh& m) {
    size_t n = m.positions.size();
    bool normals = m.normals.size() == n && n > 0, uvs = m.uvs.size() == n && n > 0;
    std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by snowfx\n";
    out += "element vertex " + std::to_string(n) + "\n";
    out += "property float x\nproperty float y\nproperty float z\n";
    if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (uvs) out += "property float u\nproperty float v\n";
    std::vector<const VertexAttribute*> attrs;
    for (auto& a : m.attributes) {
        if (a.data.size() != n * a.components) continue;  // malformed: not per vertex
        attrs.push_back(&a);
        for (auto& c : attribute_columns(a)) out += "property float " + c + "\n";
    }
    if (m.triangle_count() > 0) {
        out += "element face " + std::to_string(m.triangle_count()) + "\n";
        out += "property list uchar uint vertex_indices\n";
    }
    out += "end_header\n";
    size_t per_vertex = 3 + (normals ? 3 : 0) + (uvs ? 2 : 0);
    for (auto* a : attrs) per_vertex += a->components;
    out.reserve(out.size() + n * per_vertex * 4 + m.triangle_count() * 13);
    for (size_t v = 0; v < n; ++v) {
        for (int k = 0; k < 3; ++k) put(out, m.positions[v][k]);
        if (normals) for (int k = 0; k < 3; ++k) put(out, m.normals[v][k]);
        if (uvs) for (int k = 0; k < 2; ++k) put(out, m.uvs[v][k]);
        for (auto* a : attrs)
            for (uint32_t k = 0; k < a->components; ++k) put(out, a->data[v * a->components + k]);
    }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        put(out, uint8_t(3));
        for (int k = 0; k < 3; ++k) put(out, m.indices[t * 3 + size_t(k)]);
    }
    return out;
}

}  // namespace snowfx
