// Reads the Stanford scans in the plugin's tests (the plugin has no mesh
// reader of its own; the benchmarks use the renderer's, bench/scan_input.h).
#pragma once

#include "abi/generator.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

namespace snowfx::test {

// Reads an ASCII PLY (vertex x y z first, then triangles) such as the Stanford scans.
inline bool read_ascii_ply(const std::string& path, plugin::InputMesh& m, std::string& why) {
    std::ifstream in(path);
    if (!in) return why = "cannot open " + path, false;
    std::string line;
    size_t nv = 0, nf = 0;
    int vprops = 0;
    bool in_vertex = false;
    while (std::getline(in, line) && line != "end_header") {
        if (line.rfind("format", 0) == 0 && line.find("ascii") == std::string::npos)
            return why = path + ": not an ASCII PLY", false;
        if (std::sscanf(line.c_str(), "element vertex %zu", &nv) == 1) in_vertex = true;
        else if (std::sscanf(line.c_str(), "element face %zu", &nf) == 1) in_vertex = false;
        else if (in_vertex && line.rfind("property", 0) == 0) ++vprops;
    }
    m.positions.resize(nv);
    for (size_t v = 0; v < nv; ++v) {
        in >> m.positions[v].x >> m.positions[v].y >> m.positions[v].z;
        for (int k = 3; k < vprops; ++k) in.ignore(std::numeric_limits<std::streamsize>::max(), ' ');
    }
    for (size_t f = 0; f < nf; ++f) {
        int k;
        uint32_t a, b, c;
        in >> k >> a >> b >> c;
        if (k != 3 || a >= nv || b >= nv || c >= nv) return why = path + ": face " + std::to_string(f) + " is not a triangle", false;
        m.indices.insert(m.indices.end(), {a, b, c});
    }
    if (!in) return why = path + ": truncated", false;
    return true;
}

}  // namespace snowfx::test
