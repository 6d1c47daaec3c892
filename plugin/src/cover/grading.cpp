// The footprint of the other targets is rasterised (conservatively, by each
// triangle's bounding box) on a grid over the target, seen along the fall;
// a two-pass chamfer transform (3x3, weights 1 and sqrt 2: within 8 % of the
// Euclidean distance) gives every cell its distance to that footprint.
#include "cover/grading.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snowfx::plugin::cover {
namespace {

double mesh_area(const core::TriMesh& m) {
    double a = 0;
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
        const glm::dvec3 p = m.positions[m.indices[f]], q = m.positions[m.indices[f + 1]], r = m.positions[m.indices[f + 2]];
        a += 0.5 * glm::length(glm::cross(q - p, r - p));
    }
    return a;
}

}  // namespace

SpacingField graded_spacing(const core::TriMesh& target, const std::vector<const core::TriMesh*>& others,
                            const glm::dvec3& fall, double spacing, double far, double margin) {
    SpacingField out;
    const double area = mesh_area(target);
    out.estimated_vertices = 2.3 * area / (spacing * spacing);
    if (!(far > spacing) || others.empty() || target.indices.empty()) return out;
    // A plane across the fall.
    const glm::dvec3 a = -fall;
    const glm::dvec3 h = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 tu = glm::normalize(glm::cross(h, a)), tv = glm::cross(a, tu);
    auto uv = [tu, tv](const glm::vec3& p) { return glm::dvec2(glm::dot(glm::dvec3(p), tu), glm::dot(glm::dvec3(p), tv)); };
    glm::dvec2 lo(1e300), hi(-1e300), olo(1e300), ohi(-1e300);
    for (const auto& p : target.positions) lo = glm::min(lo, uv(p)), hi = glm::max(hi, uv(p));
    for (const auto* m : others)
        for (const auto& p : m->positions) olo = glm::min(olo, uv(p)), ohi = glm::max(ohi, uv(p));
    // Entirely within the others' (expanded) extent: nothing to gain.
    const double reach = margin + 2 * far;
    if (lo.x >= olo.x - reach && lo.y >= olo.y - reach && hi.x <= ohi.x + reach && hi.y <= ohi.y + reach) return out;

    const double cell = std::max(spacing, std::max(hi.x - lo.x, hi.y - lo.y) / 2048.0);
    const int nx = int(std::ceil((hi.x - lo.x) / cell)) + 1, ny = int(std::ceil((hi.y - lo.y) / cell)) + 1;
    const float inf = std::numeric_limits<float>::max();
    std::vector<float> dist(size_t(nx) * ny, inf);
    std::vector<uint8_t> covered(size_t(nx) * ny, 0);
    auto rasterise = [&](const core::TriMesh& m, auto&& mark) {
        for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
            glm::dvec2 b0(1e300), b1(-1e300);
            for (int k = 0; k < 3; ++k) {
                const glm::dvec2 q = uv(m.positions[m.indices[f + k]]);
                b0 = glm::min(b0, q), b1 = glm::max(b1, q);
            }
            const int i0 = std::max(0, int(std::floor((b0.x - lo.x) / cell))), i1 = std::min(nx - 1, int(std::floor((b1.x - lo.x) / cell)));
            const int j0 = std::max(0, int(std::floor((b0.y - lo.y) / cell))), j1 = std::min(ny - 1, int(std::floor((b1.y - lo.y) / cell)));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) mark(size_t(j) * nx + i);
        }
    };
    for (const auto* m : others) rasterise(*m, [&](size_t c) { dist[c] = 0; });
    rasterise(target, [&](size_t c) { covered[c] = 1; });
    const float d1 = float(cell), d2 = float(cell * std::sqrt(2.0));
    auto relax = [&](int i, int j, int di, int dj, float w) {
        const int a2 = i + di, b2 = j + dj;
        if (a2 < 0 || b2 < 0 || a2 >= nx || b2 >= ny) return;
        const float o = dist[size_t(b2) * nx + a2];
        if (o < inf) dist[size_t(j) * nx + i] = std::min(dist[size_t(j) * nx + i], o + w);
    };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) relax(i, j, -1, 0, d1), relax(i, j, 0, -1, d1), relax(i, j, -1, -1, d2), relax(i, j, 1, -1, d2);
    for (int j = ny - 1; j >= 0; --j)
        for (int i = nx - 1; i >= 0; --i) relax(i, j, 1, 0, d1), relax(i, j, 0, 1, d1), relax(i, j, 1, 1, d2), relax(i, j, -1, 1, d2);

    auto edge_at = [=](double d) { return float(std::min(far, spacing + std::max(0.0, d - margin) * 0.5)); };
    double projected = 0, estimate = 0;
    for (size_t c = 0; c < dist.size(); ++c)
        if (covered[c]) {
            const double L = edge_at(dist[c]);
            projected += cell * cell, estimate += cell * cell / (L * L);
        }
    if (!(projected > 0)) return out;
    estimate *= 2.3 * area / projected;  // (the target's area per projected area: a tilted terrain has more)
    if (estimate > 0.8 * out.estimated_vertices) return out;  // little to gain
    out.estimated_vertices = estimate;
    auto grid = std::make_shared<std::vector<float>>(std::move(dist));
    out.max_edge = [=](const glm::vec3& p) {
        const glm::dvec2 q = uv(p);
        const int i = std::clamp(int(std::floor((q.x - lo.x) / cell)), 0, nx - 1);
        const int j = std::clamp(int(std::floor((q.y - lo.y) / cell)), 0, ny - 1);
        return edge_at((*grid)[size_t(j) * nx + i]);
    };
    return out;
}

}  // namespace snowfx::plugin::cover
