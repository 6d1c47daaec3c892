// Context: input meshes brought to world space (validated), host services.
#include "abi/generator.h"

#include <cmath>
#include <cstddef>

namespace snowfx::plugin {
namespace {

std::string mesh_label(const snowfx_mesh_in& m, uint32_t i) {
    return "meshes[" + std::to_string(i) + "]" + (m.name ? std::string(" '") + m.name + "'" : std::string());
}

InputMesh to_world(const snowfx_mesh_in& m, uint32_t index) {
    const std::string where = mesh_label(m, index);
    if (m.vertex_count > 0 && !m.positions) throw InvalidArgument(where + ": positions is NULL");
    if (m.triangle_count > 0 && !m.indices) throw InvalidArgument(where + ": indices is NULL");
    if (m.attribute_count > 0 && !m.attributes) throw InvalidArgument(where + ": attributes is NULL");
    const float* t = m.transform;
    for (int i = 0; i < 12; ++i)
        if (!std::isfinite(t[i])) throw InvalidArgument(where + ": transform: non-finite value");
    // Column-major 3x4: columns x, y, z axes, then translation.
    glm::mat3 lin(t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8]);
    glm::vec3 trans(t[9], t[10], t[11]);
    if (std::abs(glm::determinant(lin)) < 1e-30f) throw InvalidArgument(where + ": transform: singular matrix");
    glm::mat3 normal_xf = glm::transpose(glm::inverse(lin));

    InputMesh out;
    out.name = m.name ? m.name : "";
    out.object_id = m.object_id;
    out.flags = m.flags;
    out.positions.resize(m.vertex_count);
    for (uint32_t v = 0; v < m.vertex_count; ++v) {
        glm::vec3 p(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InvalidArgument(where + ": positions[" + std::to_string(v) + "] is not finite");
        out.positions[v] = lin * p + trans;
    }
    out.indices.assign(m.indices, m.indices + size_t(m.triangle_count) * 3);
    for (size_t i = 0; i < out.indices.size(); ++i)
        if (out.indices[i] >= m.vertex_count)
            throw InvalidArgument(where + ": indices[" + std::to_string(i) + "] = " + std::to_string(out.indices[i]) +
                                  " is out of range (vertex_count " + std::to_string(m.vertex_count) + ")");
    out.normals.assign(m.vertex_count, glm::vec3(0));
    if (m.normals) {
        for (uint32_t v = 0; v < m.vertex_count; ++v) {
            glm::vec3 n = normal_xf * glm::vec3(m.normals[3 * v], m.normals[3 * v + 1], m.normals[3 * v + 2]);
            float len = glm::length(n);
            out.normals[v] = (std::isfinite(len) && len > 0) ? n / len : glm::vec3(0);
        }
    } else {
        // Area-weighted vertex normals of the world-space triangles.
        for (size_t f = 0; f + 2 < out.indices.size(); f += 3) {
            uint32_t a = out.indices[f], b = out.indices[f + 1], c = out.indices[f + 2];
            glm::vec3 n = glm::cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
            out.normals[a] += n, out.normals[b] += n, out.normals[c] += n;
        }
        for (auto& n : out.normals) {
            float len = glm::length(n);
            n = len > 0 ? n / len : glm::vec3(0);
        }
    }
    if (m.uvs) {
        out.uvs.resize(m.vertex_count);
        for (uint32_t v = 0; v < m.vertex_count; ++v) out.uvs[v] = {m.uvs[2 * v], m.uvs[2 * v + 1]};
    }
    for (uint32_t a = 0; a < m.attribute_count; ++a) {
        const snowfx_attribute& at = m.attributes[a];
        std::string an = at.name ? at.name : "";
        if (an.empty()) throw InvalidArgument(where + ": attributes[" + std::to_string(a) + "]: name is empty");
        if (at.components == 0) throw InvalidArgument(where + ": attribute '" + an + "': components is 0");
        if (!at.data && m.vertex_count > 0) throw InvalidArgument(where + ": attribute '" + an + "': data is NULL");
        InputMesh::Attribute out_a{an, at.components, {}};
        out_a.data.assign(at.data, at.data + size_t(m.vertex_count) * at.components);
        out.attributes.push_back(std::move(out_a));
    }
    return out;
}

}  // namespace

Context::Context(const snowfx_generate_input& in) : in_(in) {
    if (in.mesh_count > 0 && !in.meshes) throw InvalidArgument("meshes: mesh_count > 0 but meshes is NULL");
    meshes_.reserve(in.mesh_count);
    for (uint32_t i = 0; i < in.mesh_count; ++i) meshes_.push_back(to_world(in.meshes[i], i));
}

void Context::log(snowfx_log_level level, const std::string& message) const {
    if (in_.host && in_.host->log) in_.host->log(in_.host->user, level, message.c_str());
}

void Context::progress(const char* stage, double fraction) const {
    if (in_.host && in_.host->progress) in_.host->progress(in_.host->user, stage, fraction);
}

uint64_t Context::memory_limit() const {
    const snowfx_host* h = in_.host;
    const size_t end = offsetof(snowfx_host, memory_limit) + sizeof(h->memory_limit);
    if (h && h->struct_size >= end && h->memory_limit > 0) return h->memory_limit;  // a 1.0 host has no such field
    return default_memory_limit();
}

void Context::check_cancel() const {
    if (in_.host && in_.host->cancelled && in_.host->cancelled(in_.host->user)) throw Cancelled();
}

}  // namespace snowfx::plugin
