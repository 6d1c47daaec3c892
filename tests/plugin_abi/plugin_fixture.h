// Test helpers: the built plugin loaded with dlopen, and small input scenes.
#pragma once

#include "snowfx/plugin.h"

#include <dlfcn.h>
#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace snowfx::test {

struct LoadedPlugin {
    void* lib = nullptr;
    snowfx_plugin_entry_fn entry = nullptr;
    const snowfx_plugin_api* api = nullptr;
    LoadedPlugin() {
        lib = dlopen(SNOWFX_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
        if (!lib) throw std::runtime_error(std::string("dlopen ") + SNOWFX_PLUGIN_PATH + ": " + dlerror());
        entry = reinterpret_cast<snowfx_plugin_entry_fn>(dlsym(lib, SNOWFX_PLUGIN_ENTRY_NAME));
        if (!entry) throw std::runtime_error("no entry point in the plugin");
        const char* err = nullptr;
        if (entry(SNOWFX_ABI_VERSION_MAJOR, SNOWFX_ABI_VERSION_MINOR, &api, &err) != SNOWFX_OK)
            throw std::runtime_error(std::string("entry refused: ") + (err ? err : ""));
    }
    ~LoadedPlugin() { /* keep loaded: thread-locals of the plugin may outlive a dlclose */ }
};

// An input mesh whose arrays live in the struct.
struct Mesh {
    std::string name;
    std::vector<float> positions;
    std::vector<uint32_t> indices;
    std::vector<float> mask;
    uint32_t flags = SNOWFX_MESH_TARGET | SNOWFX_MESH_OCCLUDER;
    uint32_t object_id = 0;
    snowfx_attribute mask_attr{};
    snowfx_mesh_in view() {
        snowfx_mesh_in m{};
        m.struct_size = sizeof m;
        m.name = name.c_str();
        m.object_id = object_id;
        m.flags = flags;
        m.transform[0] = m.transform[4] = m.transform[8] = 1.0f;
        m.vertex_count = uint32_t(positions.size() / 3);
        m.positions = positions.data();
        m.triangle_count = uint32_t(indices.size() / 3);
        m.indices = indices.data();
        if (!mask.empty()) {
            mask_attr = {sizeof(snowfx_attribute), "mask", 1, mask.data()};
            m.attribute_count = 1;
            m.attributes = &mask_attr;
        }
        return m;
    }
};

// A square of side `size` at height y, facing up, split into n x n quads.
inline Mesh grid_plane(float size, int n, float y = 0) {
    Mesh m;
    m.name = "plane";
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.positions.insert(m.positions.end(), {-size / 2 + size * i / n, y, -size / 2 + size * j / n});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    return m;
}

// An axis-aligned box (outward-facing triangles, 8 shared vertices).
inline Mesh box(glm::vec3 lo, glm::vec3 hi) {
    Mesh m;
    m.name = "box";
    for (int k = 0; k < 8; ++k)
        m.positions.insert(m.positions.end(), {k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
    const uint32_t f[] = {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                          2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5};
    m.indices.assign(f, f + 36);
    return m;
}

inline snowfx_param_value number_param(const char* name, snowfx_param_type type, double a, double b = 0, double c = 0) {
    snowfx_param_value v{};
    v.struct_size = sizeof v;
    v.name = name;
    v.type = type;
    v.number[0] = a, v.number[1] = b, v.number[2] = c;
    return v;
}

inline snowfx_param_value string_param(const char* name, snowfx_param_type type, const char* s) {
    snowfx_param_value v{};
    v.struct_size = sizeof v;
    v.name = name;
    v.type = type;
    v.string = s;
    return v;
}

// A generate input that owns its arrays (the C struct points into them).
struct Input {
    std::vector<snowfx_mesh_in> meshes;
    std::vector<snowfx_param_value> params;
    snowfx_generate_input in{};
    Input(std::vector<snowfx_mesh_in> m, std::vector<snowfx_param_value> p, uint64_t seed = 1)
        : meshes(std::move(m)), params(std::move(p)) {
        in.struct_size = sizeof in;
        in.mesh_count = uint32_t(meshes.size());
        in.meshes = meshes.empty() ? nullptr : meshes.data();
        in.param_count = uint32_t(params.size());
        in.params = params.empty() ? nullptr : params.data();
        in.seed = seed;
        in.fps = 24;
    }
    Input(const Input&) = delete;
    Input& operator=(const Input&) = delete;
};

}  // namespace snowfx::test
