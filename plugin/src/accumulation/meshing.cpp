#include "accumulation/meshing.h"

#include "accumulation/random.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::accumulation {
namespace {

glm::vec3 grid_normal(const Heightfield& f, int i, int j, bool with_snow) {
    auto h = [&](int a, int b) {
        const size_t k = f.index(std::clamp(a, 0, f.nx() - 1), std::clamp(b, 0, f.nz() - 1));
        return with_snow ? f.surface(k) : double(f.ground()[k]);
    };
    const double gx = (h(i + 1, j) - h(i - 1, j)) / ((std::min(i + 1, f.nx() - 1) - std::max(i - 1, 0)) * f.dx());
    const double gz = (h(i, j + 1) - h(i, j - 1)) / ((std::min(j + 1, f.nz() - 1) - std::max(j - 1, 0)) * f.dx());
    return glm::normalize(glm::vec3(float(-gx), 1.0f, float(-gz)));
}

// Two triangles per cell, counter-clockwise seen from +y (normal up).
void grid_triangles(int nx, int nz, uint32_t base, bool flip, std::vector<uint32_t>& out) {
    const size_t start = out.size();
    out.resize(start + size_t(nx - 1) * size_t(nz - 1) * 6);
    tbb::parallel_for(tbb::blocked_range<int>(0, nz - 1, 16), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j)
            for (int i = 0; i < nx - 1; ++i) {
                const uint32_t a = base + uint32_t(j * nx + i), b = a + 1, c = a + uint32_t(nx), d = c + 1;
                uint32_t* t = &out[start + (size_t(j) * size_t(nx - 1) + size_t(i)) * 6];
                if (!flip) { t[0] = a; t[1] = c; t[2] = b; t[3] = b; t[4] = c; t[5] = d; }
                else       { t[0] = a; t[1] = b; t[2] = c; t[3] = b; t[4] = d; t[5] = c; }
            }
    });
}

}  // namespace

plugin::OutMesh snow_mesh(const Heightfield& f, double bias, double hits_to_white) {
    plugin::OutMesh m;
    m.name = "snow";
    m.material = "snow";
    const int nx = f.nx(), nz = f.nz();
    const size_t n = f.size();
    m.positions.resize(2 * n);
    m.normals.resize(2 * n);
    plugin::OutMesh::Attribute depth{"snow_depth", 1, std::vector<float>(2 * n, 0.0f)};
    plugin::OutMesh::Attribute white{"whiteness", 1, std::vector<float>(2 * n, 0.0f)};
    tbb::parallel_for(tbb::blocked_range<int>(0, nz, 16), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j)
            for (int i = 0; i < nx; ++i) {
                const size_t k = f.index(i, j);
                const float x = float(f.x0() + i * f.dx()), z = float(f.z0() + j * f.dx());
                const float g = f.ground()[k];
                m.positions[k] = glm::vec3(x, float(f.surface(k) - bias), z);
                m.positions[n + k] = glm::vec3(x, float(g - 2 * bias), z);
                m.normals[k] = grid_normal(f, i, j, true);
                m.normals[n + k] = glm::vec3(0, -1, 0);
                depth.data[k] = float(f.depth(k));
                white.data[k] = f.whiteness(k, hits_to_white);
            }
    });
    grid_triangles(nx, nz, 0, false, m.indices);
    grid_triangles(nx, nz, uint32_t(n), true, m.indices);
    // Side walls along the border, outward facing.
    auto wall = [&](size_t a, size_t b) {  // a -> b runs counter-clockwise seen from above
        const uint32_t ta = uint32_t(a), tb = uint32_t(b), ba = uint32_t(n + a), bb = uint32_t(n + b);
        m.indices.insert(m.indices.end(), {ta, ba, tb, tb, ba, bb});
    };
    for (int i = 0; i + 1 < nx; ++i) wall(f.index(i + 1, 0), f.index(i, 0));                 // z = z0 side
    for (int i = 0; i + 1 < nx; ++i) wall(f.index(i, nz - 1), f.index(i + 1, nz - 1));       // z = z1 side
    for (int j = 0; j + 1 < nz; ++j) wall(f.index(0, j), f.index(0, j + 1));                 // x = x0 side
    for (int j = 0; j + 1 < nz; ++j) wall(f.index(nx - 1, j + 1), f.index(nx - 1, j));       // x = x1 side
    m.attributes.push_back(std::move(depth));
    m.attributes.push_back(std::move(white));
    return m;
}

plugin::OutMesh terrain_mesh(const Heightfield& f, const std::vector<glm::vec3>& colors, double hits_to_white) {
    plugin::OutMesh m;
    m.name = "terrain";
    m.material = "terrain";
    const size_t n = f.size();
    m.positions.resize(n);
    m.normals.resize(n);
    plugin::OutMesh::Attribute color{"color", 3, std::vector<float>(3 * n)};
    const glm::vec3 white(0.9f);
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const size_t k = f.index(i, j);
            m.positions[k] = glm::vec3(float(f.x0() + i * f.dx()), f.ground()[k], float(f.z0() + j * f.dx()));
            m.normals[k] = grid_normal(f, i, j, false);
            const glm::vec3 c = colors.empty() ? glm::vec3(0.2f) : colors[k];
            const glm::vec3 w = c + (white - c) * f.whiteness(k, hits_to_white);
            color.data[3 * k] = w.x; color.data[3 * k + 1] = w.y; color.data[3 * k + 2] = w.z;
        }
    grid_triangles(f.nx(), f.nz(), 0, false, m.indices);
    m.attributes.push_back(std::move(color));
    return m;
}

plugin::OutPoints particle_points(const ParticlePool& pool, double radius, uint64_t seed, uint64_t step) {
    plugin::OutPoints p;
    p.name = "falling_snow";
    p.material = "snow";
    for (size_t i = 0; i < pool.size(); ++i) {
        if (!pool.alive[i]) continue;
        StreamRng rng(seed ^ 0x726164697573ull, i, step);
        const float r = float(radius) * (0.7f + 0.6f * rng.uniform());
        p.xyzr.emplace_back(pool.pos[i], r);
    }
    return p;
}

}  // namespace snowfx::plugin::accumulation
