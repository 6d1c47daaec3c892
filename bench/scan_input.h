// The scanned meshes for the plugin benchmarks: a minimal ASCII PLY reader
// (the Stanford scans: vertex x y z first, faces as lists; the plugin has no
// mesh reader of its own, it takes meshes through the ABI) and a wall clock.
#pragma once

#include <glm/glm.hpp>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace snowfx::bench {

inline bool read_ascii_ply(const std::string& path, std::vector<glm::vec3>& pos, std::vector<uint32_t>& idx) {
    std::ifstream f(path);
    if (!f) return false;
    std::string line;
    size_t nv = 0, nf = 0;
    while (std::getline(f, line)) {
        std::istringstream s(line);
        std::string w;
        s >> w;
        if (w == "format" && line.find("ascii") == std::string::npos) return false;
        if (w == "element") {
            std::string what;
            size_t n;
            s >> what >> n;
            if (what == "vertex") nv = n; else if (what == "face") nf = n;
        } else if (w == "end_header") {
            break;
        }
    }
    pos.resize(nv);
    for (size_t i = 0; i < nv; ++i) {
        std::getline(f, line);
        std::istringstream s(line);
        s >> pos[i].x >> pos[i].y >> pos[i].z;
    }
    for (size_t i = 0; i < nf; ++i) {
        std::getline(f, line);
        std::istringstream s(line);
        size_t k;
        s >> k;
        std::vector<uint32_t> poly(k);
        for (auto& v : poly) s >> v;
        for (size_t t = 1; t + 1 < k; ++t) idx.insert(idx.end(), {poly[0], poly[t], poly[t + 1]});
    }
    return bool(f);
}

inline double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace snowfx::bench
