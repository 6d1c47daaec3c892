// Angle-of-repose stability, step 2: settling the loose snow (the part of the
// deposit that did not stick, stability.cpp), mass moved over the surface
// graph of every target (surface_graph.h; vertex mass = thickness * area).
//
// Every vertex is one of:
//   holding   its face tilts less than repose - 5 deg: loose snow may rest on
//             it; its snow top is T = y + vertical depth (fixed layer + loose);
//   shedding  steeper: loose snow passes through it and never stays;
//   blocked   a holding vertex with a solid directly above it (a foot standing
//             on the ground): loose snow never enters it.
//
// The stable state is local and checked on every edge: a holding vertex
// carrying loose snow stands no higher than each holding neighbour's top, or
// each lower shedding neighbour's surface (a rim; a rising one is a wall it
// leans on), plus tan(repose) times their horizontal distance, and no higher
// than its clearance under an overhang. So at rest no vertex stands above
// its neighbours by more than one repose step: a spike is not a stable
// state, whatever the mesh (a fine scan with sliver triangles and pits
// included). Triangles of holding vertices are also limited by their
// snow-top gradient (not only edge slopes), so a pile is a cone whatever the
// mesh's edge directions.
//
// Rounds until (almost) nothing is on a shedding vertex:
//   1. Sliding. Shedding vertices, highest first, pass all their loose snow
//      down to neighbours lower than themselves, in proportion to the drop
//      per distance (multiple-flow routing: a sheet spreads instead of
//      converging into one vertex); a holding neighbour takes at most what
//      lifts its top to the giver's height. What is left, with no lower
//      neighbour: if the snow around already stands above the vertex, it is
//      buried (it becomes holding: a pocket fills up and overflows); else it
//      falls over the edge: straight down from half a spacing beyond, onto
//      the target below, or it is lost and reported. What arrived on holding
//      vertices is piled (step 2) each time the pass has come down a spacing.
//   2. Piling. Every holding vertex with loose snow is brought to the stable
//      state above: excess above a holding neighbour's repose line is shared
//      between the two; above a lower shedding neighbour's line it spills onto
//      it (it slides on); above its clearance it goes to a lower neighbour
//      with room, or falls; at a free boundary more than half a spacing of
//      repose slope above its fixed layer falls over the edge. A rising
//      shedding neighbour that the snow top reaches is buried.
// On one surface every move takes mass from a higher place to a lower one (a
// snow top or a surface point; a fall never lands on snow standing above
// the edge), so the potential energy falls with each move and no parcel can
// cycle. The rounds stop when one moves less than 1e-4 of the loose mass
// (what is left stays on its steep vertex, counted). Moves below a
// thousandth of the spacing in depth over a spacing-sized vertex are not
// made. Serial and in a fixed order (heights, then a FIFO): deterministic.
#include "cover/coverage.h"
#include "cover/surface_graph.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace snowfx::plugin::cover {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A slope is relaxed when it exceeds tan(repose) * (1 + kTol), to
// tan(repose) * (1 - kTol): final slopes within ~0.2 deg of the repose angle.
constexpr double kTol = 0.005;
constexpr int kMaxRounds = 200;

enum Kind : uint8_t { kShedding, kHolding, kBlocked };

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
        queued_.assign(nv, 0);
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
                    // Mass per metre of vertical depth: the horizontal projection of
                    // the vertex's area, kept >= 0.2 of it so a buried wall has a column.
                    k_[i] = density_ * c.area[v] * std::max(up, 0.2);
                    hfix_[i] = p_[i].y + (up > 0.2 ? c.thickness[v] / up : 0.0);
                    cap_[i] = up > 0 ? clearance(p_[i]) : p_[i].y;
                    const bool stable = c.area[v] > 0 && up >= cos_stable;
                    kind_[i] = !stable ? kShedding : (cap_[i] > hfix_[i] ? kHolding : kBlocked);
                }
            });
        }
        // Sliding order: highest first, ties by index.
        order_.resize(nv);
        std::iota(order_.begin(), order_.end(), 0u);
        std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
            return p_[a].y != p_[b].y ? p_[a].y > p_[b].y : a < b;
        });
    }

    double run(const std::vector<std::vector<double>>& loose_kg) {
        double total = 0;
        for (const auto& l : loose_kg)
            for (double m : l) total += std::max(m, 0.0);
        eps_ = 1e-12 * total;
        min_move_ = std::max(eps_, 1e-3 * spacing_ * density_ * spacing_ * spacing_);
        for (size_t si = 0; si < surfaces_.size(); ++si)
            for (size_t v = 0; v < loose_kg[si].size(); ++v)
                if (loose_kg[si][v] > 0) loose_[g_.offset[si] + v] = loose_kg[si][v];
        for (uint32_t i = 0; i < loose_.size(); ++i) touched(i);
        int round = 0;
        for (; round < kMaxRounds; ++round) {
            const double slid = slide();
            steps_ += pile();
            // The tail: parcels that spilled over a rim the pass had already passed
            // take one more round each. Once a round moves less than 1e-4 of the
            // loose snow, what is still on a steep vertex stays there (counted).
            if (!(slid > 1e-4 * total)) break;
            if (ctx_) ctx_->check_cancel();
        }
        if (ctx_) {
            if (round == kMaxRounds)
                ctx_->log(SNOWFX_LOG_WARNING, "cover: stability stopped after " + std::to_string(kMaxRounds) +
                                                  " rounds with snow still sliding");
            ctx_->log(SNOWFX_LOG_INFO, "cover: stability settled in " + std::to_string(round + 1) + " rounds, " +
                                           std::to_string(steps_) + " piling steps; " + std::to_string(buried_) +
                                           " steep vertices buried by settled snow");
        }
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
    // The height loose snow next to i is measured against: the snow top where
    // snow rests, the surface where it slides.
    double level(uint32_t i) const { return kind_[i] == kHolding ? top(i) : double(p_[i].y); }
    bool full(uint32_t i) const { return kind_[i] == kHolding && top(i) >= cap_[i]; }
    // The smallest move: a thousandth of the spacing in depth over a vertex of
    // the sample spacing's size (a scan's far smaller vertices do not make
    // the piling crawl with ever smaller moves).
    double negligible(uint32_t) const { return min_move_; }
    double hdist(uint32_t a, uint32_t b) const {
        return std::hypot(double(p_[a].x) - p_[b].x, double(p_[a].z) - p_[b].z);
    }

    // Height of free space above a point: to the first surface above, or the
    // point itself when that surface is seen from behind (inside a solid).
    double clearance(const glm::vec3& q) const {
        core::RayHit h = scene_.intersect(q + glm::vec3(0, float(lift_), 0), glm::vec3(0, 1, 0), 0.0f, 1e30f);
        if (!h.hit) return kInf;
        if (h.geometric_normal.y > 0) return q.y;
        return q.y + lift_ + h.t;
    }

    // Vertex i changed: it and its holding neighbours with loose snow may be unstable.
    void touched(uint32_t i) {
        queue(i);
        for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1]; ++k) queue(g_.nb[k]);
    }
    void queue(uint32_t i) {
        if (kind_[i] == kHolding && !queued_[i] && loose_[i] > negligible(i)) queued_[i] = 1, fifo_.push_back(i);
    }
    void give(uint32_t from, uint32_t to, double m) {
        loose_[from] = std::max(0.0, loose_[from] - m);  // rounding only: m <= loose by construction
        loose_[to] += m;
    }
    bool can_bury(uint32_t u) const { return kind_[u] == kShedding && normal_[u].y > 0 && cap_[u] > p_[u].y; }
    void bury(uint32_t u) {
        kind_[u] = kHolding;
        ++buried_;
        hfix_[u] = p_[u].y;  // its own (thin, cohesive) layer is not counted in the top
        touched(u);
    }

    // --- 1. sliding ---------------------------------------------------------------
    // One pass over the shedding vertices, highest first. Returns the mass
    // that was on them.
    double slide() {
        double moved = 0;
        double piled_at = kInf;
        for (uint32_t u : order_) {
            // Pile what arrived each time the pass has come down one spacing: what
            // spills over a ledge's rim lands lower, still ahead in this pass, so a
            // cascade down many small ledges (a scanned surface) takes one pass,
            // not one round per ledge; and a pile is relaxed once per band of
            // arrivals, not once per arrival.
            if (p_[u].y < piled_at - spacing_) steps_ += pile(), piled_at = p_[u].y;
            if (kind_[u] == kHolding || !(loose_[u] > negligible(u))) continue;
            moved += loose_[u];
            slide_from(u);
        }
        return moved;
    }

    void slide_from(uint32_t u) {
        double m = loose_[u];
        loose_[u] = 0;
        const double y = p_[u].y;
        // Receivers: lower surfaces (take anything) and lower snow tops (up to y).
        double wsum = 0;
        for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
            const uint32_t w = g_.nb[k];
            if (kind_[w] == kBlocked || full(w)) continue;
            const double drop = y - level(w);
            if (drop > 0) wsum += drop / glm::length(glm::dvec3(p_[u]) - glm::dvec3(p_[w]));
        }
        if (wsum > 0) {
            // Shares by drop per distance; a holding receiver capped at its room.
            double left = m, uncapped = 0;
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kBlocked || full(w)) continue;
                const double drop = y - level(w);
                if (!(drop > 0)) continue;
                const double share = m * (drop / glm::length(glm::dvec3(p_[u]) - glm::dvec3(p_[w]))) / wsum;
                double part = share;
                if (kind_[w] == kHolding) part = std::min(share, k_[w] * std::min(drop, cap_[w] - top(w)));
                else uncapped += share;
                part = std::min(part, left);
                left -= part;
                loose_[w] += part;
                touched(w);
            }
            // The capped shares' rest goes to the lower surfaces, in the same proportions.
            if (left > 0 && uncapped > 0) {
                const double rest = left;
                uint32_t last = u;
                for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1] && left > 0; ++k) {
                    const uint32_t w = g_.nb[k];
                    if (kind_[w] != kShedding || !(y - p_[w].y > 0)) continue;
                    const double share = m * ((y - p_[w].y) / glm::length(glm::dvec3(p_[u]) - glm::dvec3(p_[w]))) / wsum;
                    const double part = std::min(left, rest * share / uncapped);
                    left -= part;
                    loose_[w] += part;
                    last = w;
                }
                if (left < 1e-9 * rest) loose_[last] += left, left = 0;  // rounding of the shares
            }
            m = left;
            if (!(m > 0)) return;
        }
        // Left over, nothing lower takes it: buried by the snow around, or it falls.
        if (can_bury(u))
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kHolding && top(w) >= y - 1e-6 * spacing_) {
                    loose_[u] = m;
                    bury(u);
                    return;
                }
            }
        glm::dvec2 out(normal_[u].x, normal_[u].z);
        if (glm::length(out) > 1e-3) out = glm::normalize(out);
        else out = g_.boundary_out[u];
        fall(u, out, m);
    }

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
                // On its own target, not onto snow standing above the edge (that
                // snow would bury it): every move on one surface goes downhill,
                // so snow cannot cycle between an edge and the pile below it.
                if (kind_[i] == kBlocked || !lower || full(i) || (same && !(level(i) < origin.y))) continue;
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

    // --- 2. piling ------------------------------------------------------------------
    size_t pile() {
        size_t steps = 0;
        while (!fifo_.empty()) {
            const uint32_t v = fifo_.front();
            fifo_.pop_front();
            queued_[v] = 0;
            settle(v);
            ++steps;
        }
        return steps;
    }

    // Brings holding vertex v to the stable state (see the top of the file).
    void settle(uint32_t v) {
        if (kind_[v] != kHolding || !(loose_[v] > negligible(v))) return;
        // Rising shedding neighbours the snow has reached are buried.
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
            const uint32_t u = g_.nb[k];
            if (p_[u].y >= p_[v].y && top(v) > p_[u].y && can_bury(u)) bury(u);
        }
        // Above its clearance (a crevice filled up): the excess leaves, to the
        // lowest neighbour with room, or else it falls from below v.
        if (k_[v] * (top(v) - cap_[v]) > negligible(v)) {
            uint32_t low = v;
            double lowest = kInf;
            for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kBlocked || full(w) || !(level(w) < top(v))) continue;
                if (level(w) < lowest) lowest = level(w), low = w;
            }
            const double m = std::min(loose_[v], k_[v] * (top(v) - std::max(cap_[v], hfix_[v])));
            // A holding neighbour takes what fits under its own clearance; the
            // rest (a crevice full to the brim) falls.
            const double room = low == v ? 0.0 : kind_[low] == kHolding ? k_[low] * (cap_[low] - top(low)) : m;
            const double taken = std::clamp(room, 0.0, m);
            if (taken > 0) {
                give(v, low, taken);
                touched(low);
            }
            if (m - taken > 0) {
                loose_[v] = std::max(0.0, loose_[v] - (m - taken));
                fall(v, glm::dvec2(0), m - taken);
            }
            touched(v);
        }
        // Free boundary: half a spacing of repose slope above its layer, the rest falls.
        if (glm::length(g_.boundary_out[v]) > 0) {
            const double allowed = hfix_[v] + slope_ * 0.5 * spacing_;
            if (k_[v] * (top(v) - allowed) > negligible(v)) {
                const double m = std::min(loose_[v], k_[v] * (top(v) - allowed));
                loose_[v] = std::max(0.0, loose_[v] - m);
                fall(v, g_.boundary_out[v], m);
                touched(v);
            }
        }
        for (uint32_t k = g_.tri_start[v]; k < g_.tri_start[v + 1]; ++k) relax_triangle(g_.tri[k]);
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) relax_edge(v, g_.nb[k]);
    }

    // The edge condition: top(v) <= level(w) + tan(repose) * distance.
    void relax_edge(uint32_t v, uint32_t w) {
        if (kind_[w] == kBlocked || full(w) || !(loose_[v] > negligible(v))) return;
        // Snow stands against a shedding neighbour that rises (a wall); it spills
        // only over one that falls away (a rim).
        if (kind_[w] == kShedding && !(p_[w].y < p_[v].y)) return;
        const double d = hdist(v, w);
        const double excess = top(v) - level(w) - slope_ * d * (1 + kTol);
        if (!(excess > 0)) return;
        const double target = slope_ * d * (1 - kTol);
        double m;
        if (kind_[w] == kHolding) {
            // Share so that both tops end one repose step apart, w within its clearance.
            m = (top(v) - top(w) - target) / (1 / k_[v] + 1 / k_[w]);
            m = std::min(m, k_[w] * (cap_[w] - top(w)));
        } else {
            m = k_[v] * (top(v) - (p_[w].y + target));  // spills over the rim; slides on
        }
        m = std::min({m, loose_[v], k_[v] * (top(v) - hfix_[v])});
        if (!(m > negligible(v))) return;
        give(v, w, m);
        touched(v), touched(w);
    }

    // Limits the snow-top gradient of triangle t to tan(repose): the tops are
    // scaled toward their mass-weighted mean (mass conserving; only loose snow
    // moves; no top rises above its clearance).
    void relax_triangle(uint32_t t) {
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
        if (!(gain > 0) || !(lose > min_move_)) return;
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
    std::vector<uint8_t> kind_, queued_;
    std::vector<double> k_, hfix_, cap_, loose_;
    std::vector<uint32_t> order_;
    std::deque<uint32_t> fifo_;
    double lost_ = 0, eps_ = 0, min_move_ = 0;
    size_t buried_ = 0, steps_ = 0;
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
