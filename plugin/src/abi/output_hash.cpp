#include "abi/output_hash.h"

namespace snowfx::plugin {

uint64_t output_hash(const Generator& g, const snowfx_generate_input& in) {
    Params p = Params::from_input(g.params, in);
    Fnv1a h;
    h.str(g.id.c_str());
    for (const auto& [name, v] : p.values()) {
        h.str(name.c_str());
        h.pod(static_cast<int32_t>(v.type));
        h.bytes(v.number, sizeof(v.number));
        h.str(v.string.c_str());
    }
    if (in.mesh_count > 0 && !in.meshes) throw InvalidArgument("meshes: mesh_count > 0 but meshes is NULL");
    h.pod(in.mesh_count);
    for (uint32_t i = 0; i < in.mesh_count; ++i) {
        const snowfx_mesh_in& m = in.meshes[i];
        h.str(m.name);
        h.pod(m.object_id);
        h.pod(m.flags);
        h.bytes(m.transform, sizeof(m.transform));
        h.pod(m.vertex_count);
        h.pod(m.triangle_count);
        uint8_t present = (m.positions ? 1 : 0) | (m.normals ? 2 : 0) | (m.uvs ? 4 : 0);
        h.pod(present);
        if (m.positions) h.bytes(m.positions, size_t(m.vertex_count) * 3 * sizeof(float));
        if (m.normals) h.bytes(m.normals, size_t(m.vertex_count) * 3 * sizeof(float));
        if (m.uvs) h.bytes(m.uvs, size_t(m.vertex_count) * 2 * sizeof(float));
        if (m.indices) h.bytes(m.indices, size_t(m.triangle_count) * 3 * sizeof(uint32_t));
        h.pod(m.attribute_count);
        for (uint32_t a = 0; m.attributes && a < m.attribute_count; ++a) {
            const snowfx_attribute& at = m.attributes[a];
            h.str(at.name);
            h.pod(at.components);
            if (at.data) h.bytes(at.data, size_t(m.vertex_count) * at.components * sizeof(float));
        }
    }
    h.pod(in.seed);
    if (g.flags & SNOWFX_GENERATOR_ANIMATED) {
        h.pod(in.frame);
        h.pod(in.time);
        h.pod(in.shutter);
        h.pod(in.fps);
    }
    return h.value();
}

}  // namespace snowfx::plugin
