// Angle-of-repose stability, step 2: settling the loose snow (the part of the
// deposit that did not stick, stability.cpp), mass moved over the surface
// graph of every target (vertex mass = thickness * vertex area).
//
// Every vertex is one of:
//   holding   its face tilts less than repose - 5 deg: loose snow may rest on
//             it; its snow top is H = y + thickness / cos(tilt) (vertical depth);
//   shedding  steeper: loose snow passes through it and never stays;
//   blocked   a holding vertex with a solid directly above it (a foot standing
//             on the ground): loose snow never enters it.
// Work is done until nothing moves:
//   * A shedding vertex sends all its loose snow to its lower neighbours, in
//     proportion to the slope toward each (multiple-flow routing: a sliding
//     sheet spreads instead of converging into one vertex). With no lower
//     neighbour (a bottom edge, a claw tip) the snow falls: a ray cast straight
//     down from just beyond the edge; it lands on the target below (and goes on
//     from there), or, hitting no target, is lost and reported. Shedding
//     vertices are processed highest first, so each passes its snow on once.
//   * On a holding vertex, every incident triangle of holding vertices whose
//     snow-top gradient exceeds tan(repose) is relaxed: the tops are scaled
//     toward their mass-weighted mean until the gradient is tan(repose)
//     (mass conserving; only loose snow moves; no top rises above its
//     clearance under an overhang). The triangle gradient, not an edge slope,
//     is limited, so a pile is a cone whatever the mesh's edge directions.
//     Loose snow standing above a lower shedding neighbour u by more than the
//     repose slope (y_u + tan(repose) * distance) spills onto it (a rim); at a
//     free boundary it may stand half a sample spacing of repose slope above
//     its fixed layer and the rest falls over the edge. A rising shedding
//     neighbour (a wall) that the snow top has reached is buried: it becomes
//     holding, so a pocket fills up and overflows instead of growing a spike.
//   * Backstops where no triangle can act (all of a vertex's triangles touch
//     walls): loose snow never stands higher than its highest neighbour plus
//     the repose slope over its longest edge, nor above its clearance (a
//     filled crevice); the excess goes to the lowest neighbour or falls.
// Loose snow thinner than 1e-3 spacing stays where it is (still counted).
// A step guard (50 steps per vertex) stops the loop with a warning: on the
// Stanford Dragon it is still reached (many small spills re-route down the
// same flanks), so there a few vertices stay unsettled (see issue 5 notes).
// The steady state: no loose-snow slope steeper than the repose angle except
// against an obstacle (snow-physics.md check 6), so no vertex can hold more
// than its neighbours plus tan(repose) times a spacing. Serial and ordered
// (a heap keyed by height, a FIFO), so the result is deterministic.
#include "cover/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

namespace snowfx::plugin::cover {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relax a triangle when its gradient exceeds tan(repose) * (1 + kTol), to
// tan(repose) * (1 - kTol): final slopes within ~0.2 deg of the repose angle.
constexpr double kTol = 0.005;

enum Kind : uint8_t { kShedding, kHolding, kBlocked };

// All targets' vertices and triangles, numbered globally.
struct SurfaceGraph {
    std::vector<uint32_t> offset;           // first global vertex of each surface
    std::vector<uint32_t> nb_start, nb;     // neighbours (CSR, global ids)
    std::vector<uint32_t> tri_start, tri;   // incident triangles (CSR, global triangle ids)
    std::vector<uint32_t> tris;             // 3 global vertex ids per triangle
    std::vector<glm::dvec2> boundary_out;   // horizontal outward direction at free-boundary vertices, else 0
};

SurfaceGraph build_graph(const std::vector<CoveredSurface>& surfaces) {
    SurfaceGraph g;
    uint32_t nv = 0;
    for (const auto& c : surfaces) g.offset.push_back(nv), nv += uint32_t(c.positions.size());
    std::vector<std::vector<uint32_t>> nb(nv), vt(nv);
    g.boundary_out.assign(nv, glm::dvec2(0));
    for (size_t si = 0; si < surfaces.size(); ++si) {
        const CoveredSurface& c = surfaces[si];
        const uint32_t o = g.offset[si];
        // Sorted undirected edges: an edge used by one triangle is a free boundary.
        std::vector<std::pair<uint64_t, uint32_t>> edges;  // (key, local face * 3 + edge)
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t t = uint32_t(g.tris.size() / 3);
            for (int e = 0; e < 3; ++e) {
                uint32_t a = c.indices[f + e], b = c.indices[f + (e + 1) % 3];
                g.tris.push_back(o + a);
                vt[o + a].push_back(t);
                nb[o + a].push_back(o + b), nb[o + b].push_back(o + a);
                edges.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(f + e)});
            }
        }
        std::sort(edges.begin(), edges.end());
        for (size_t i = 0; i < edges.size();) {
            size_t j = i;
            while (j < edges.size() && edges[j].first == edges[i].first) ++j;
            if (j - i == 1) {
                const uint32_t fe = edges[i].second, f = fe - fe % 3, e = fe % 3;
                const glm::dvec3 a = c.positions[c.indices[f + e]], b = c.positions[c.indices[f + (e + 1) % 3]],
                                 d = c.positions[c.indices[f + (e + 2) % 3]];
                // Outward in the face's plane: away from the opposite vertex.
                glm::dvec3 along = glm::normalize(b - a), out = (a - d) - along * glm::dot(a - d, along);
                glm::dvec2 h(out.x, out.z);
                if (glm::length(h) > 0) h = glm::normalize(h);
                g.boundary_out[o + c.indices[f + e]] += h;
                g.boundary_out[o + c.indices[f + (e + 1) % 3]] += h;
            }
            i = j;
        }
    }
    for (auto& d : g.boundary_out)
        if (glm::length(d) > 1e-9) d = glm::normalize(d);
    g.nb_start.assign(nv + 1, 0);
    g.tri_start.assign(nv + 1, 0);
    for (uint32_t v = 0; v < nv; ++v) {
        std::sort(nb[v].begin(), nb[v].end());
        nb[v].erase(std::unique(nb[v].begin(), nb[v].end()), nb[v].end());
        g.nb_start[v + 1] = g.nb_start[v] + uint32_t(nb[v].size());
        g.tri_start[v + 1] = g.tri_start[v] + uint32_t(vt[v].size());
    }
    g.nb.reserve(g.nb_start[nv]);
    g.tri.reserve(g.tri_start[nv]);
    for (uint32_t v = 0; v < nv; ++v) {
        g.nb.insert(g.nb.end(), nb[v].begin(), nb[v].end());
        g.tri.insert(g.tri.end(), vt[v].begin(), vt[v].end());
    }
    return g;
}

class Settler {
public:
    Settler(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s, double spacing,
            double scene_scale, const Context* ctx)
        : surfaces_(surfaces), scene_(scene), ctx_(ctx), g_(build_graph(surfaces)),
          slope_(std::tan(glm::radians(s.repose_deg))), density_(s.density), spacing_(spacing),
          lift_(1e-5 * scene_scale) {
        const size_t nv = g_.nb_start.size() - 1;
        p_.resize(nv), normal_.resize(nv), kind_.resize(nv), k_.resize(nv), hfix_.resize(nv), cap_.resize(nv);
        loose_.assign(nv, 0.0);
        in_heap_.assign(nv, 0), in_fifo_.assign(nv, 0);
        const double cos_stable = std::cos(glm::radians(s.repose_deg - 5.0));
        for (size_t si = 0; si < surfaces.size(); ++si) {
            const CoveredSurface& c = surfaces[si];
            const uint32_t o = g_.offset[si];
            tbb::parallel_for(tbb::blocked_range<size_t>(0, c.positions.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t v = r.begin(); v != r.end(); ++v) {
                    const uint32_t i = o + uint32_t(v);
                    p_[i] = c.positions[v];
                    normal_[i] = c.normals[v];
                    const double up = c.support[v].y;
                    // Kept in [0.2, 1] so a buried wall vertex still has a column.
                    k_[i] = density_ * c.area[v] * std::max(up, 0.2);
                    hfix_[i] = p_[i].y + (up > 0.2 ? c.thickness[v] / up : 0.0);
                    cap_[i] = up > 0 ? clearance(p_[i]) : p_[i].y;
                    const bool stable = c.area[v] > 0 && up >= cos_stable;
                    kind_[i] = !stable ? kShedding : (cap_[i] > hfix_[i] ? kHolding : kBlocked);
                }
            });
        }
    }

    double run(const std::vector<std::vector<double>>& loose_kg) {
        double total = 0;
        for (const auto& l : loose_kg)
            for (double m : l) total += std::max(m, 0.0);
        // Moves below this are left where they are (still counted): without it the
        // flow splits into ever smaller parcels that never stop.
        eps_ = 1e-12 * total;
        for (size_t si = 0; si < surfaces_.size(); ++si)
            for (size_t v = 0; v < loose_kg[si].size(); ++v) {
                const uint32_t i = g_.offset[si] + uint32_t(v);
                if (!(loose_kg[si][v] > 0)) continue;
                loose_[i] = loose_kg[si][v];
                if (kind_[i] == kHolding) push(i);
                else push_heap(i);  // a blocked vertex holds nothing: it sheds too
            }
        size_t steps = 0;
        const size_t max_steps = 50 * k_.size() + 10000000;
        for (;;) {
            if (!heap_.empty()) {
                const uint32_t u = heap_.top().second;
                heap_.pop();
                in_heap_[u] = 0;
                if (kind_[u] == kHolding) push(u);  // buried since it was queued
                else route(u);
            } else if (!fifo_.empty()) {
                const uint32_t v = fifo_.front();
                fifo_.pop_front();
                in_fifo_[v] = 0;
                settle(v);
            } else {
                break;
            }
            if ((++steps & 0xffff) == 0 && ctx_) ctx_->check_cancel();
            if (steps > max_steps) {  // a guard, not expected: leave the rest where it is
                if (ctx_) ctx_->log(SNOWFX_LOG_WARNING, "cover: stability stopped after " + std::to_string(steps) +
                                                            " steps before every slope settled");
                break;
            }
        }
        if (ctx_)
            ctx_->log(SNOWFX_LOG_INFO, "cover: stability settled in " + std::to_string(steps) + " steps; " +
                                           std::to_string(buried_) + " steep vertices buried by settled snow");
        for (size_t si = 0; si < surfaces_.size(); ++si) {
            CoveredSurface& c = surfaces_[si];
            for (size_t v = 0; v < c.positions.size(); ++v) {
                const uint32_t i = g_.offset[si] + uint32_t(v);
                if (loose_[i] > 0) c.thickness[v] += loose_[i] / (density_ * c.area[v]);
            }
        }
        return lost_;
    }

private:
    double top(uint32_t i) const { return hfix_[i] + loose_[i] / k_[i]; }
    // Loose snow thinner than a thousandth of the spacing is left where it is
    // (still counted): without it the flow splits into ever smaller parcels.
    double negligible(uint32_t i) const { return std::max(eps_, 1e-3 * spacing_ * k_[i]); }
    double hdist(uint32_t a, uint32_t b) const {
        return std::hypot(double(p_[a].x) - p_[b].x, double(p_[a].z) - p_[b].z);
    }

    // Height of free space above a point: to the first surface above, or 0
    // when that surface is seen from behind (the point is inside a solid).
    double clearance(const glm::vec3& q) const {
        core::RayHit h = scene_.intersect(q + glm::vec3(0, float(lift_), 0), glm::vec3(0, 1, 0), 0.0f, 1e30f);
        if (!h.hit) return kInf;
        if (h.geometric_normal.y > 0) return q.y;
        return q.y + lift_ + h.t;
    }

    void push(uint32_t i) {
        if (kind_[i] == kHolding) {
            if (!in_fifo_[i]) in_fifo_[i] = 1, fifo_.push_back(i);
        } else {
            push_heap(i);
        }
    }
    void push_heap(uint32_t i) {
        if (!in_heap_[i]) in_heap_[i] = 1, heap_.push({p_[i].y, i});
    }
    // After vertex i changed: it and its neighbours that carry loose snow may be unstable.
    void touched(uint32_t i) {
        push(i);
        for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1]; ++k)
            if (loose_[g_.nb[k]] > negligible(g_.nb[k]) && kind_[g_.nb[k]] == kHolding) push(g_.nb[k]);
    }
    void give(uint32_t from, uint32_t to, double m) {
        loose_[from] -= m;
        loose_[to] += m;
        if (loose_[from] < 0) loose_[from] = 0;  // rounding only: m <= loose by construction
    }

    // A shedding vertex passes all its loose snow downhill, or it falls.
    void route(uint32_t u) {
        const double m = loose_[u];
        if (!(m > negligible(u))) return;
        double wsum = 0;
        for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) wsum += weight(u, g_.nb[k]);
        if (wsum > 0) {
            double left = m;
            uint32_t last = u;
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k)
                if (weight(u, g_.nb[k]) > 0) last = g_.nb[k];
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                const double wt = weight(u, w);
                if (!(wt > 0)) continue;
                const double part = w == last ? left : std::min(left, m * wt / wsum);
                left -= part;
                loose_[w] += part;
                touched(w);
            }
            loose_[u] = 0;
            return;
        }
        // Nothing lower takes it: a neighbour's snow already stands above u, so u
        // is buried and holds the snow; or it is an edge and the snow falls.
        if (can_bury(u))
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kHolding && top(w) >= p_[u].y) { bury(u); return; }
            }
        glm::dvec2 out(normal_[u].x, normal_[u].z);
        if (glm::length(out) > 1e-3) out = glm::normalize(out);
        else out = g_.boundary_out[u];
        loose_[u] = 0;
        fall(u, out, m);
    }
    // Downhill: toward a lower surface, or a lower snow top where snow rests.
    double weight(uint32_t u, uint32_t w) const {
        if (kind_[w] == kBlocked || (kind_[w] == kHolding && top(w) >= cap_[w])) return 0;
        const double drop = p_[u].y - (kind_[w] == kHolding ? top(w) : double(p_[w].y));
        if (!(drop > 0)) return 0;
        return drop / glm::length(glm::dvec3(p_[u]) - glm::dvec3(p_[w]));
    }
    bool can_bury(uint32_t u) const { return kind_[u] == kShedding && normal_[u].y > 0 && cap_[u] > p_[u].y; }

    // Snow leaving vertex u over an edge, outward along `out` (horizontal):
    // straight down from half a spacing beyond, onto the target below or lost.
    void fall(uint32_t u, glm::dvec2 out, double m) {
        // Beyond an edge, start just above it: a base edge resting on the ground
        // lands on it. Straight below a tip (no outward direction), just below.
        const bool beyond = glm::length(out) > 0.5;
        const glm::vec3 origin = p_[u] + glm::vec3(float(out.x), 0, float(out.y)) * float(0.5 * spacing_) +
                                 glm::vec3(0, float(beyond ? lift_ : -lift_), 0);
        glm::vec3 o = origin;
        for (int tries = 0; tries < 8; ++tries) {
            core::RayHit h = scene_.intersect(o, glm::vec3(0, -1, 0), 0.0f, 1e30f);
            if (!h.hit || h.geometry >= surfaces_.size()) break;
            const uint32_t first = g_.offset[h.geometry];
            const bool same = u >= first && u < first + surfaces_[h.geometry].positions.size();
            const uint32_t* t = &surfaces_[h.geometry].indices[size_t(h.triangle) * 3];
            const float w[3] = {1 - h.u - h.v, h.u, h.v};
            int best = -1;
            for (int k = 0; k < 3; ++k) {  // the nearest vertex lower than u that can take snow
                const uint32_t i = first + t[k];
                // Lower than u; on another target (resting on this one) level with it will do.
                const bool lower = same ? p_[i].y < p_[u].y : p_[i].y <= origin.y;
                if (kind_[i] == kBlocked || !lower || (kind_[i] == kHolding && top(i) >= cap_[i])) continue;
                if (best < 0 || w[k] > w[best]) best = k;
            }
            if (best >= 0) {
                loose_[first + t[best]] += m;
                touched(first + t[best]);
                return;
            }
            // Only the surface around u itself, no lower: go on below it.
            o.y -= h.t + float(lift_);
        }
        lost_ += m;
    }

    // A holding vertex with loose snow: spill over rims and free edges, bury
    // walls it has reached, relax its triangles.
    void settle(uint32_t v) {
        if (!(loose_[v] > negligible(v)) || kind_[v] != kHolding) return;
        // Over a rim: the lowest repose line from a lower shedding neighbour.
        double level = kInf;
        uint32_t rim = v;
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
            const uint32_t u = g_.nb[k];
            if (kind_[u] != kShedding) continue;
            if (p_[u].y < p_[v].y) {
                const double l = p_[u].y + slope_ * hdist(u, v);
                if (l < level) level = l, rim = u;
            } else if (top(v) > p_[u].y && can_bury(u)) {
                bury(u);
            }
        }
        const double h = top(v);
        if (rim != v && k_[v] * (h - std::max(level, hfix_[v])) > negligible(v)) {
            const double m = std::min(loose_[v], k_[v] * (h - std::max(level, hfix_[v])));
            give(v, rim, m);
            touched(rim), touched(v);
        }
        if (glm::length(g_.boundary_out[v]) > 0) {
            const double allowed = hfix_[v] + slope_ * 0.5 * spacing_;
            if (k_[v] * (top(v) - allowed) > negligible(v)) {
                const double m = std::min(loose_[v], k_[v] * (top(v) - allowed));
                loose_[v] -= m;
                if (loose_[v] < 0) loose_[v] = 0;
                fall(v, g_.boundary_out[v], m);
                touched(v);
            }
        }
        for (uint32_t k = g_.tri_start[v]; k < g_.tri_start[v + 1]; ++k) relax(g_.tri[k]);
        spike_guard(v);
    }

    // Backstop where no triangle relaxes v (all its triangles touch walls):
    // loose snow never stands higher than its highest neighbour plus the
    // repose slope over the longest edge; the excess goes to the lowest one.
    void spike_guard(uint32_t v) {
        if (!(loose_[v] > negligible(v))) return;
        double highest = -kInf, lowest = kInf, reach = spacing_;
        uint32_t low = v;
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
            const uint32_t w = g_.nb[k];
            if (kind_[w] == kBlocked) continue;
            const double e = kind_[w] == kHolding ? top(w) : double(p_[w].y);
            highest = std::max(highest, e), reach = std::max(reach, hdist(v, w));
            if (e < lowest && !(kind_[w] == kHolding && top(w) >= cap_[w])) lowest = e, low = w;
        }
        // Above its clearance (a crevice filled up): the excess leaves, to the
        // lowest neighbour with room, or else it falls from below v.
        if (k_[v] * (top(v) - cap_[v]) > negligible(v)) {
            const double m = std::min(loose_[v], k_[v] * (top(v) - std::max(cap_[v], hfix_[v])));
            if (low != v) {
                give(v, low, m);
                touched(low);
            } else {
                loose_[v] -= m;
                fall(v, glm::dvec2(0), m);
            }
            touched(v);
            return;
        }
        if (low == v) return;
        const double limit = std::max(highest + slope_ * reach, hfix_[v]);
        const double m = std::min(loose_[v], k_[v] * (top(v) - limit));
        if (!(m > negligible(v))) return;
        give(v, low, m);
        touched(low), touched(v);
    }

    void bury(uint32_t u) {
        kind_[u] = kHolding;
        ++buried_;
        hfix_[u] = p_[u].y;  // its own (thin, cohesive) layer is not counted in the top
        touched(u);
        if (loose_[u] > 0) push(u);
    }

    // Limits the snow-top gradient of triangle t to tan(repose).
    void relax(uint32_t t) {
        const uint32_t* v = &g_.tris[size_t(t) * 3];
        for (int i = 0; i < 3; ++i)
            if (kind_[v[i]] != kHolding) return;
        const double e1x = double(p_[v[1]].x) - p_[v[0]].x, e1z = double(p_[v[1]].z) - p_[v[0]].z;
        const double e2x = double(p_[v[2]].x) - p_[v[0]].x, e2z = double(p_[v[2]].z) - p_[v[0]].z;
        const double det = e1x * e2z - e1z * e2x;
        const double area3 = 0.5 * glm::length(glm::cross(glm::dvec3(p_[v[1]] - p_[v[0]]), glm::dvec3(p_[v[2]] - p_[v[0]])));
        if (!(std::abs(0.5 * det) > 0.05 * area3)) return;  // seen edge-on from above (a wall)
        const double H[3] = {top(v[0]), top(v[1]), top(v[2])};
        const double d1 = H[1] - H[0], d2 = H[2] - H[0];
        const double gx = (d1 * e2z - e1z * d2) / det, gz = (e1x * d2 - e2x * d1) / det;
        const double grad = std::hypot(gx, gz);
        if (!(grad > slope_ * (1 + kTol))) return;
        const double K = k_[v[0]] + k_[v[1]] + k_[v[2]];
        const double mean = (k_[v[0]] * H[0] + k_[v[1]] * H[1] + k_[v[2]] * H[2]) / K;
        double f = slope_ * (1 - kTol) / grad;
        for (int i = 0; i < 3; ++i) {
            if (H[i] > mean && hfix_[v[i]] > mean) f = std::max(f, (hfix_[v[i]] - mean) / (H[i] - mean));  // only loose snow moves
            if (H[i] < mean && cap_[v[i]] < mean) f = std::max(f, (mean - cap_[v[i]]) / (mean - H[i]));    // overhang above
        }
        if (!(f < 1 - 1e-9)) return;
        double dm[3], lose = 0, gain = 0;
        for (int i = 0; i < 3; ++i) {
            dm[i] = k_[v[i]] * (H[i] - mean) * (f - 1);
            if (dm[i] < 0) dm[i] = std::max(dm[i], -loose_[v[i]]), lose -= dm[i];
            else gain += dm[i];
        }
        if (!(lose > eps_) || !(gain > 0) || !(lose > 1e-3 * spacing_ * std::min({k_[v[0]], k_[v[1]], k_[v[2]]}))) return;
        for (int i = 0; i < 3; ++i) {
            if (dm[i] < 0) loose_[v[i]] = std::max(0.0, loose_[v[i]] + dm[i]);
            else loose_[v[i]] += dm[i] * (lose / gain);  // what the donors gave, exactly shared
        }
        for (int i = 0; i < 3; ++i) touched(v[i]);
    }

    std::vector<CoveredSurface>& surfaces_;
    const core::RayScene& scene_;
    const Context* ctx_;
    SurfaceGraph g_;
    const double slope_, density_, spacing_, lift_;
    std::vector<glm::vec3> p_, normal_;
    std::vector<uint8_t> kind_, in_heap_, in_fifo_;
    std::vector<double> k_, hfix_, cap_, loose_;
    std::priority_queue<std::pair<float, uint32_t>> heap_;  // highest first; ties by id
    std::deque<uint32_t> fifo_;
    double lost_ = 0, eps_ = 0;
    size_t buried_ = 0;
};

}  // namespace

double settle_loose_snow(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                         double spacing, double scene_scale, std::vector<std::vector<double>> loose_kg,
                         const Context* ctx) {
    if (ctx) ctx->progress("cover: stability", 0.0);
    Settler settler(surfaces, scene, s, spacing, scene_scale, ctx);
    const double lost = settler.run(loose_kg);
    if (ctx) ctx->progress("cover: stability", 1.0);
    return lost;
}

}  // namespace snowfx::plugin::cover
