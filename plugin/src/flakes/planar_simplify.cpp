// Edge-collapse simplification of a planar mesh with heights (planar_mesh.h),
// Garland–Heckbert quadrics on (x, y, z = height_scale·height). The mesh
// stays a manifold with boundary: that is what keeps the extruded flake
// watertight, so every collapse is checked combinatorially (link condition)
// and geometrically (no triangle around the moved vertex flips in the plane).
// A wedge mesh (mirror tags set) keeps every vertex on the mirror lines it
// lies on, and counts only its outline edges towards the budget (its mirror
// edges are not walls once the wedge is unfolded).
#include "flakes/planar_mesh.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

namespace snowfx::plugin::flakes {

namespace {

// Symmetric 4x4 quadric, upper triangle.
struct Quadric {
    double a[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    void add_plane(double nx, double ny, double nz, double d, double w) {
        const double p[4] = {nx, ny, nz, d};
        int k = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i; j < 4; ++j) a[k++] += w * p[i] * p[j];
    }
    void operator+=(const Quadric& o) { for (int i = 0; i < 10; ++i) a[i] += o.a[i]; }
    double error(double x, double y, double z) const {
        const double v[4] = {x, y, z, 1};
        double e = 0;
        int k = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i; j < 4; ++j, ++k) e += (i == j ? 1.0 : 2.0) * a[k] * v[i] * v[j];
        return e;
    }
};

struct Candidate {
    double cost;
    uint32_t a, b;          // collapse b into a
    uint32_t stamp_a, stamp_b;
    bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
};

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

class Simplifier {
public:
    Simplifier(PlanarMesh& m, double hs) : m_(m), hs_(hs) {
        const size_t nv = m.xy.size();
        vtris_.resize(nv);
        alive_.assign(m.triangles.size(), 1);
        stamp_.assign(nv, 0);
        boundary_.assign(nv, 0);
        quadric_.resize(nv);
        for (uint32_t t = 0; t < m.triangles.size(); ++t)
            for (uint32_t v : m.triangles[t]) vtris_[v].push_back(t);
        wedge_ = !m.mirror.empty();
        if (!wedge_) m.mirror.assign(nv, 0);
        for (auto& e : m.boundary_edges()) {
            boundary_[e[0]] = boundary_[e[1]] = 1;
            boundary_count_ += outline(e[0], e[1]);
        }
        triangle_count_ = int64_t(m.triangles.size());
        for (auto& t : m.triangles) {
            const glm::dvec3 p0 = pos(t[0]), p1 = pos(t[1]), p2 = pos(t[2]);
            glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
            const double len = glm::length(n);
            if (len <= 0) continue;
            n /= len;
            const double area = 0.5 * len;
            for (uint32_t v : t) quadric_[v].add_plane(n.x, n.y, n.z, -glm::dot(n, p0), area);
        }
        // Outline constraint: a vertical plane through each boundary edge,
        // weighted strongly so the silhouette is what simplification keeps.
        for (auto& e : m.boundary_edges()) {
            const glm::dvec2 d = m.xy[e[1]] - m.xy[e[0]];
            const double len = glm::length(d);
            if (len <= 0) continue;
            const glm::dvec2 nrm(d.y / len, -d.x / len);
            const double w = 20.0 * len;
            for (uint32_t v : e) quadric_[v].add_plane(nrm.x, nrm.y, 0, -glm::dot(nrm, m.xy[e[0]]), w);
        }
    }

    void run(int64_t budget) {
        for (uint32_t t = 0; t < m_.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = m_.triangles[t][k], b = m_.triangles[t][(k + 1) % 3];
                if (a < b || is_boundary_edge(a, b)) push(a, b);
            }
        while (2 * triangle_count_ + 2 * boundary_count_ > budget && !heap_.empty()) {
            const Candidate c = heap_.top();
            heap_.pop();
            if (stamp_[c.a] != c.stamp_a || stamp_[c.b] != c.stamp_b) continue;
            collapse(c);
        }
        compact();
    }

private:
    glm::dvec3 pos(uint32_t v) const { return {m_.xy[v].x, m_.xy[v].y, hs_ * m_.height[v]}; }
    // A boundary edge a–b that becomes a wall (not one along a mirror line).
    bool outline(uint32_t a, uint32_t b) const { return (m_.mirror[a] & m_.mirror[b]) == 0; }
    // Outline edges at v (boundary edges not on a mirror line), and mirror edges.
    int outline_edges_at(uint32_t v) {
        int n = 0;
        for (uint32_t w : neighbours(v)) n += is_boundary_edge(v, w) && outline(v, w);
        return n;
    }
    int mirror_edges_at(uint32_t v) {
        int n = 0;
        for (uint32_t w : neighbours(v)) n += is_boundary_edge(v, w) && !outline(v, w);
        return n;
    }

    // Live triangles around v (dead ones pruned lazily).
    std::vector<uint32_t>& tris(uint32_t v) {
        auto& l = vtris_[v];
        l.erase(std::remove_if(l.begin(), l.end(), [&](uint32_t t) { return !alive_[t]; }), l.end());
        return l;
    }
    std::vector<uint32_t> edge_tris(uint32_t a, uint32_t b) {
        std::vector<uint32_t> out;
        for (uint32_t t : tris(a)) {
            auto& tr = m_.triangles[t];
            if (tr[0] == b || tr[1] == b || tr[2] == b) out.push_back(t);
        }
        return out;
    }
    bool is_boundary_edge(uint32_t a, uint32_t b) { return edge_tris(a, b).size() == 1; }
    std::vector<uint32_t> neighbours(uint32_t v) {
        std::vector<uint32_t> out;
        for (uint32_t t : tris(v))
            for (uint32_t w : m_.triangles[t])
                if (w != v) out.push_back(w);
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
        return out;
    }

    // Where the merged vertex goes and what it costs; false if not allowed.
    bool plan(uint32_t a, uint32_t b, glm::dvec2& xy, double& h, double& cost) {
        const auto et = edge_tris(a, b);
        if (et.empty()) return false;
        const bool boundary_edge = et.size() == 1;
        // Link condition (with a virtual vertex closing the boundary): the
        // common neighbours of a and b are exactly the edge's opposite vertices.
        if (boundary_[a] && boundary_[b] && !boundary_edge) return false;
        const auto na = neighbours(a), nb = neighbours(b);
        std::vector<uint32_t> common;
        std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
        if (common.size() != et.size()) return false;
        // A wedge's last mirror edge where its outline meets a mirror line must
        // stay: collapsed, the unfolded copies would touch at one vertex (a pinch).
        if (boundary_edge && wedge_ && !outline(a, b) && mirror_edges_at(a) == 1 && mirror_edges_at(b) == 1)
            return false;
        // An isolated triangle (all three edges on the outline) must stay.
        if (boundary_edge) {
            const auto& t = m_.triangles[et[0]];
            const uint32_t c = (t[0] != a && t[0] != b) ? t[0] : (t[1] != a && t[1] != b) ? t[1] : t[2];
            if (is_boundary_edge(a, c) && is_boundary_edge(b, c)) return false;
        }
        Quadric q = quadric_[a];
        q += quadric_[b];
        // Candidate positions: a boundary vertex stays put when the other end
        // is interior; the merged vertex stays on every mirror line a or b is on.
        struct Option { glm::dvec2 xy; double h; uint8_t mirror; };
        Option opts[3];
        int n = 0;
        const uint8_t ma = m_.mirror[a], mb = m_.mirror[b];
        if (boundary_[a] && !boundary_[b]) opts[n++] = {m_.xy[a], m_.height[a], ma};
        else if (boundary_[b] && !boundary_[a]) opts[n++] = {m_.xy[b], m_.height[b], mb};
        else {
            opts[n++] = {m_.xy[a], m_.height[a], ma};
            opts[n++] = {m_.xy[b], m_.height[b], mb};
            opts[n++] = {0.5 * (m_.xy[a] + m_.xy[b]), 0.5 * (m_.height[a] + m_.height[b]), uint8_t(ma & mb)};
        }
        cost = 1e300;
        for (int i = 0; i < n; ++i) {
            if ((opts[i].mirror & (ma | mb)) != (ma | mb)) continue;
            const double e = q.error(opts[i].xy.x, opts[i].xy.y, hs_ * opts[i].h);
            if (e < cost) { cost = e; xy = opts[i].xy; h = opts[i].h; mirror = opts[i].mirror; }
        }
        return cost < 1e300;
    }
    uint8_t mirror = 0;  // plan(): the chosen position's mirror lines

    void push(uint32_t a, uint32_t b) {
        glm::dvec2 xy;
        double h, cost;
        if (!plan(a, b, xy, h, cost)) return;
        heap_.push({std::max(cost, 0.0), a, b, stamp_[a], stamp_[b]});
    }

    // No surviving triangle around a or b may flip or collapse in the plane.
    bool keeps_orientation(uint32_t a, uint32_t b, const glm::dvec2& xy) {
        for (uint32_t v : {a, b})
            for (uint32_t t : tris(v)) {
                const auto& tr = m_.triangles[t];
                if ((tr[0] == a || tr[1] == a || tr[2] == a) && (tr[0] == b || tr[1] == b || tr[2] == b)) continue;
                glm::dvec2 p[3];
                for (int k = 0; k < 3; ++k) p[k] = (tr[k] == a || tr[k] == b) ? xy : m_.xy[tr[k]];
                const double before = cross2(m_.xy[tr[0]], m_.xy[tr[1]], m_.xy[tr[2]]);
                if (cross2(p[0], p[1], p[2]) <= 1e-3 * std::abs(before)) return false;
            }
        return true;
    }

    void collapse(const Candidate& c) {
        const uint32_t a = c.a, b = c.b;
        glm::dvec2 xy;
        double h, cost;
        if (!plan(a, b, xy, h, cost) || !keeps_orientation(a, b, xy)) return;
        const auto et = edge_tris(a, b);
        const uint8_t merged_mirror = mirror;
        // A boundary edge's collapse joins its two neighbouring boundary edges
        // into one: recount the outline edges there (a mirror line may meet the outline).
        const int outline_before = et.size() == 1 ? outline_edges_at(a) + outline_edges_at(b) - int(outline(a, b)) : 0;
        for (uint32_t t : et) alive_[t] = 0;
        triangle_count_ -= int64_t(et.size());
        for (uint32_t t : tris(b)) {
            for (auto& v : m_.triangles[t])
                if (v == b) v = a;
            vtris_[a].push_back(t);
        }
        vtris_[b].clear();
        m_.xy[a] = xy;
        m_.height[a] = h;
        m_.mirror[a] = merged_mirror;
        if (et.size() == 1) boundary_count_ += outline_edges_at(a) - outline_before;
        boundary_[a] = boundary_[a] | boundary_[b];
        quadric_[a] += quadric_[b];
        ++stamp_[a];
        ++stamp_[b];
        // Only edges at a changed cost (its quadric moved); edges elsewhere are
        // re-validated by plan() when they come off the heap.
        for (uint32_t n : neighbours(a)) push(a, n);
    }

    void compact() {
        std::vector<int32_t> remap(m_.xy.size(), -1);
        PlanarMesh out;
        for (uint32_t t = 0; t < m_.triangles.size(); ++t) {
            if (!alive_[t]) continue;
            std::array<uint32_t, 3> tr;
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = m_.triangles[t][k];
                if (remap[v] < 0) {
                    remap[v] = int32_t(out.xy.size());
                    out.xy.push_back(m_.xy[v]);
                    out.height.push_back(m_.height[v]);
                    if (wedge_) out.mirror.push_back(m_.mirror[v]);
                }
                tr[k] = uint32_t(remap[v]);
            }
            out.triangles.push_back(tr);
        }
        m_ = std::move(out);
    }

    PlanarMesh& m_;
    double hs_;
    std::vector<std::vector<uint32_t>> vtris_;
    std::vector<uint8_t> alive_, boundary_;
    std::vector<uint32_t> stamp_;
    std::vector<Quadric> quadric_;
    std::priority_queue<Candidate> heap_;
    int64_t triangle_count_ = 0, boundary_count_ = 0;  // boundary_count_: outline edges only
    bool wedge_ = false;
};

}  // namespace

void simplify(PlanarMesh& mesh, int64_t solid_budget, double height_scale) {
    if (solid_triangle_count(mesh) <= solid_budget) return;
    Simplifier s(mesh, height_scale);
    s.run(solid_budget);
}

}  // namespace snowfx::plugin::flakes
