// Points scattered over the covered surfaces, area-weighted, where the snow
// is thicker than a threshold. Point i depends only on (seed, i): the same
// points whatever the thread count.
#include "core/rng.h"
#include "mold/mold.h"

#include <algorithm>

namespace snowfx::plugin::mold {

std::vector<SnowPoint> scatter_points(const cover::Coverage& cov, size_t count, uint64_t seed, double min_thickness) {
    struct Tri { uint32_t surface; uint32_t first; };
    std::vector<Tri> tris;
    std::vector<double> cdf;
    double total = 0;
    for (uint32_t si = 0; si < cov.surfaces.size(); ++si) {
        const auto& c = cov.surfaces[si];
        for (uint32_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            if (c.thickness[t[0]] <= min_thickness && c.thickness[t[1]] <= min_thickness &&
                c.thickness[t[2]] <= min_thickness)
                continue;
            glm::dvec3 a = c.positions[t[0]], b = c.positions[t[1]], d = c.positions[t[2]];
            total += 0.5 * glm::length(glm::cross(b - a, d - a));
            tris.push_back({si, f});
            cdf.push_back(total);
        }
    }
    std::vector<SnowPoint> out;
    if (tris.empty() || !(total > 0)) return out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        core::Rng rng(seed, core::kStreamScatter, i);
        double u = rng.uniform_double() * total;
        size_t k = std::min(size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()), tris.size() - 1);
        const auto& c = cov.surfaces[tris[k].surface];
        const uint32_t* t = &c.indices[tris[k].first];
        float r1 = rng.uniform(), r2 = rng.uniform();
        if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
        float w0 = 1 - r1 - r2;
        SnowPoint p;
        p.position = w0 * c.positions[t[0]] + r1 * c.positions[t[1]] + r2 * c.positions[t[2]];
        glm::vec3 n = w0 * c.normals[t[0]] + r1 * c.normals[t[1]] + r2 * c.normals[t[2]];
        p.normal = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 1, 0);
        p.thickness = float(w0 * c.thickness[t[0]] + r1 * c.thickness[t[1]] + r2 * c.thickness[t[2]]);
        if (p.thickness > min_thickness) out.push_back(p);
    }
    return out;
}

}  // namespace snowfx::plugin::mold
