// The scanned meshes for the plugin benchmarks (the plugin takes meshes
// through the ABI and has no reader of its own): read with the renderer's
// PLY reader, scene/mesh_io, so there is one PLY reader in the project.
#pragma once

#include "harness/harness.h"
#include "scene/mesh_io.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace snowfx::bench {

// False (and the reader's error on stderr) when the file cannot be read.
inline bool read_scan(const std::string& path, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    try {
        TriangleMesh m = read_mesh(path);
        pos = std::move(m.positions);
        idx = std::move(m.indices);
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return false;
    }
}

}  // namespace snowfx::bench
