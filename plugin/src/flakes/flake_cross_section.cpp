#include "flakes/flake_cross_section.h"

#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::flakes {

double enclosed_volume(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
    double v = 0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::dvec3 a(p[idx[t]]), b(p[idx[t + 1]]), c(p[idx[t + 2]]);
        v += glm::dot(a, glm::cross(b, c));
    }
    return v / 6;
}

double projected_face_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx, glm::dvec3 axis) {
    axis = glm::normalize(axis);
    double a = 0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::dvec3 p0(p[idx[t]]), p1(p[idx[t + 1]]), p2(p[idx[t + 2]]);
        a += std::abs(glm::dot(glm::cross(p1 - p0, p2 - p0), axis));
    }
    return a / 4;  // ½ per triangle area, ½ for the two faces
}

double silhouette_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx, glm::dvec3 dir, int res) {
    if (p.empty()) return 0;
    dir = glm::normalize(dir);
    // An orthonormal basis (u, v) of the image plane.
    const glm::dvec3 helper = std::abs(dir.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(helper, dir)), v = glm::cross(dir, u);
    glm::dvec2 lo(1e300), hi(-1e300);
    std::vector<glm::dvec2> q(p.size());
    for (size_t i = 0; i < p.size(); ++i) {
        q[i] = {glm::dot(glm::dvec3(p[i]), u), glm::dot(glm::dvec3(p[i]), v)};
        lo = glm::min(lo, q[i]);
        hi = glm::max(hi, q[i]);
    }
    const double side = std::max(hi.x - lo.x, hi.y - lo.y) * (1 + 1e-9), px = side / res;
    if (!(px > 0)) return 0;
    std::vector<uint8_t> covered(size_t(res) * res, 0);
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::dvec2 a = (q[idx[t]] - lo) / px, b = (q[idx[t + 1]] - lo) / px, c = (q[idx[t + 2]] - lo) / px;
        const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (area2 == 0) continue;  // edge-on: covers no pixel centre of its own
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))),
                  x1 = std::min(res - 1, int(std::ceil(std::max({a.x, b.x, c.x})))),
                  y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))),
                  y1 = std::min(res - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
        const double s = area2 > 0 ? 1 : -1;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 c0(x + 0.5, y + 0.5);
                auto edge = [&](const glm::dvec2& e0, const glm::dvec2& e1) {
                    return s * ((e1.x - e0.x) * (c0.y - e0.y) - (e1.y - e0.y) * (c0.x - e0.x));
                };
                if (edge(a, b) >= 0 && edge(b, c) >= 0 && edge(c, a) >= 0) covered[size_t(y) * res + x] = 1;
            }
    }
    size_t n = 0;
    for (uint8_t c : covered) n += c;
    return double(n) * px * px;
}

double mean_silhouette_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx, int directions,
                            int res) {
    // A Fibonacci spiral over the upper hemisphere: equal-area, deterministic.
    const double golden = common::kPi * (3 - std::sqrt(5.0));
    double sum = 0;
    for (int i = 0; i < directions; ++i) {
        const double z = (i + 0.5) / directions, r = std::sqrt(1 - z * z), phi = golden * i;
        sum += silhouette_area(p, idx, {r * std::cos(phi), r * std::sin(phi), z}, res);
    }
    return sum / directions;
}

namespace {
// Largest distance between two of the points: over their convex hull
// (Andrew's monotone chain), whose few vertices are compared pairwise.
double planar_diameter(std::vector<glm::dvec2> q) {
    std::sort(q.begin(), q.end(), [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<glm::dvec2> hull(2 * q.size() + 1);
    size_t k = 0;
    for (size_t i = 0; i < q.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
        hull[k++] = q[i];
    }
    for (size_t i = q.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
        hull[k++] = q[i];
    }
    double d2 = 0;
    for (size_t i = 0; i < k; ++i)
        for (size_t j = i + 1; j < k; ++j) d2 = std::max(d2, glm::dot(hull[i] - hull[j], hull[i] - hull[j]));
    return std::sqrt(d2);
}
}  // namespace

double projected_span(const std::vector<glm::vec3>& p, glm::dvec3 dir) {
    if (p.size() < 2) return 0;
    dir = glm::normalize(dir);
    const glm::dvec3 helper = std::abs(dir.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 u = glm::normalize(glm::cross(helper, dir)), v = glm::cross(dir, u);
    std::vector<glm::dvec2> q(p.size());
    for (size_t i = 0; i < p.size(); ++i) q[i] = {glm::dot(glm::dvec3(p[i]), u), glm::dot(glm::dvec3(p[i]), v)};
    return planar_diameter(std::move(q));
}

double mean_projected_span(const std::vector<glm::vec3>& p, int directions) {
    const double golden = common::kPi * (3 - std::sqrt(5.0));
    double sum = 0;
    for (int i = 0; i < directions; ++i) {
        const double z = (i + 0.5) / directions, r = std::sqrt(1 - z * z), phi = golden * i;
        sum += projected_span(p, {r * std::cos(phi), r * std::sin(phi), z});
    }
    return sum / directions;
}

double span(const std::vector<glm::vec3>& p) {
    if (p.empty()) return 0;
    glm::dvec3 c(0);
    for (auto& x : p) c += glm::dvec3(x);
    c /= double(p.size());
    double r = 0;
    for (auto& x : p) r = std::max(r, glm::length(glm::dvec3(x) - c));
    return 2 * r;
}

}  // namespace snowfx::plugin::flakes
