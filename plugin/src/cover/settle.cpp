// Angle-of-repose stability, step 2: settling the loose snow (the part of the
// deposit that did not stick, stability.cpp), mass moved over the settling
// graph of every target (cluster_graph.h: small patches of vertices, the
// vertices themselves on a mesh as coarse as the spacing; below, "vertex" is
// such a node; its mass = thickness * area).
//
// Every vertex is one of (by the face it rests on, `support`):
//   holding    tilt below repose - 5 deg, open sky: loose snow may rest on it;
//              its snow top is T = y + vertical depth (fixed layer + loose);
//   shedding   steeper, but facing up (tilt below 87 deg): snow on it is
//              pressed onto it by gravity and slides down along it;
//   free       vertical or overhanging: nothing presses snow onto it, so
//              snow that reaches it falls straight down from it;
//   sheltered  would hold, but the whole fall cone is blocked (under a coil,
//              a roof, a mushroom's cap): loose snow never slides or spreads
//              onto it; only snow falling from directly above lands on it
//              (a fall from a vertex that is itself under a blocked sky, snow
//              that slid in under the shelter, passes on: deliver), and it
//              rests as a repose cone where the fall landed, not spread over
//              the patch (fall_landing.h);
//   blocked    holding with a solid directly above (a foot on the ground).
//
// Falling. Snow leaves a vertex straight down from just outside it (from half
// a spacing beyond it, horizontally outward); the ray lands on the nearest
// vertex of the triangle it hits that can take snow, lower than where it
// started: on the same target lower down, on another target (the snow then
// counts as landed there), or on nothing or a non-target occluder (it left).
//
// The stable state is local and checked on every edge: a holding vertex
// carrying loose snow stands no higher than each holding neighbour's top, or
// each lower shedding or free neighbour's surface (a rim; a rising one is a
// wall it leans on), plus tan(repose) times their horizontal distance, and no
// higher than its clearance under an overhang. Triangles of holding vertices
// are also limited by their snow-top gradient, so a pile is a cone whatever
// the mesh's edge directions.
//
// One loop, until nothing moves:
//   1. Routing, highest vertex first (a heap): a shedding vertex passes all
//      its loose snow to the neighbours lower than itself, in proportion to
//      the drop per distance (a sheet spreads instead of converging into one
//      vertex); a holding neighbour takes at most what lifts its top to the
//      giver's height; a free one lets it fall. What is left, with no lower
//      neighbour that takes it: buried if the snow around stands as high (a
//      pocket fills up), else it falls; under a blocked sky (it slid there)
//      it is not buried for leading in under a shelter: it falls on.
//   2. Piling (a FIFO), each time the routing front has come down a spacing:
//      every holding vertex with loose snow is brought to the stable state:
//      excess above a holding neighbour's repose line is shared between the
//      two; above a lower shedding or free neighbour's line it spills onto it
//      (and slides or falls on); above its clearance it goes to lower
//      neighbours with room, or leaves (not through the host: overflow); at
//      a free mesh boundary more than half a spacing of repose slope above
//      its fixed layer falls over the edge.
// Every move takes mass from a higher place to a lower one (a fall never lands
// on snow of its own target standing above the edge), so the potential energy
// falls with each move and nothing cycles. Moves below a thousandth of the
// spacing in depth over a spacing-sized vertex are not made.
//
// Parallel: the vertex classes, clearance rays and fall rays are computed for
// all vertices at once; the mass moves are serial in a fixed order (heights,
// then a FIFO), so the result does not depend on the thread count.
#include "cover/coverage.h"
#include "cover/cluster_graph.h"
#include "cover/fall_landing.h"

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
// A slope is relaxed when it exceeds tan(repose) * (1 + kTol), to
// tan(repose) * (1 - kTol): final slopes within ~0.2 deg of the repose angle.
constexpr double kTol = 0.005;
// Faces tilted more than acos(kContact) (87 deg) do not carry snow: it falls.
constexpr double kContact = kFacesUp;
constexpr int64_t kUnknown = -2, kLeft = -1;
// Steps (a spacing each) snow that may not rest where it fell passes on
// before it leaves the scene.
constexpr int kPassOn = 64;

enum Kind : uint8_t { kShedding, kHolding, kSheltered, kBlocked, kFree };

class Settler {
public:
    Settler(const ClusterGraph& g, std::vector<CoveredSurface>& surfaces, const core::RayScene& scene,
            const CoverSettings& s, double spacing, double scene_scale, const Context* ctx)
        : surfaces_(surfaces), scene_(scene), ctx_(ctx), g_(g), slope_(std::tan(glm::radians(s.repose_deg))),
          density_(s.density), spacing_(spacing), lift_(1e-5 * scene_scale) {
        const size_t nn = g_.size();
        p_.resize(nn), spill_.resize(nn), dark_.resize(nn), from_.resize(nn), normal_.resize(nn), kind_.resize(nn), k_.resize(nn), hfix_.resize(nn), cap_.resize(nn);
        loose_.assign(nn, 0.0);
        foreign_.assign(nn, 0.0);
        queued_.assign(nn, 0);
        in_heap_.assign(nn, 0);
        land_.assign(nn, kUnknown);
        const double cos_stable = std::cos(glm::radians(s.repose_deg - 5.0));
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nn, 1024), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                const CoveredSurface& c = surfaces[g_.surface[i]];
                const uint32_t o = g_.offset[g_.surface[i]];
                double fixed = 0, open = 0, unmasked = 0;
                for (uint32_t k = g_.member_start[i]; k < g_.member_start[i + 1]; ++k) {
                    const uint32_t v = g_.member[k] - o;
                    fixed += c.thickness[v] * c.area[v];
                    open = std::max(open, double(c.exposure[v]));
                    unmasked = std::max(unmasked, double(c.mask[v]));
                }
                p_[i] = c.positions[g_.rep[i] - o];
                spill_[i] = from_[i] = c.positions[g_.spill[i] - o];
                normal_[i] = g_.normal[i];
                const double up = g_.support[i].y, area = g_.area[i];
                // Mass per metre of vertical depth: the horizontal projection of
                // the node's area, kept >= 0.2 of it so a buried wall has a column.
                k_[i] = density_ * area * std::max(up, 0.2);
                hfix_[i] = p_[i].y + (up > 0.2 && area > 0 ? fixed / area / up : 0.0);
                cap_[i] = up > 0 ? clearance(p_[i]) : p_[i].y;
                if (!(area > 0) || up < kContact) kind_[i] = kFree;
                else if (up < cos_stable) kind_[i] = kShedding;
                else if (!(cap_[i] > hfix_[i])) kind_[i] = kBlocked;
                else if (!(open > 0) || !(unmasked > 0)) kind_[i] = kSheltered;
                else kind_[i] = kHolding;
                dark_[i] = !(open > 0);  // nodes are all open or all dark (cluster_graph.h)
            }
        });
    }

    Settled run(const std::vector<std::vector<double>>& loose_kg) {
        double total = 0;
        for (const auto& l : loose_kg)
            for (double m : l) total += std::max(m, 0.0);
        min_move_ = std::max(1e-12 * total, 1e-3 * spacing_ * density_ * spacing_ * spacing_);
        for (size_t si = 0; si < surfaces_.size(); ++si)
            for (size_t v = 0; v < loose_kg[si].size(); ++v)
                if (loose_kg[si][v] > 0) loose_[g_.node_of[g_.offset[si] + v]] += loose_kg[si][v];
        precompute_falls();
        for (uint32_t i = 0; i < loose_.size(); ++i) touched(i);

        // Route highest first; pile what arrived each time the front has come
        // down a spacing (a cascade down many small ledges then takes one pass).
        double piled_at = kInf;
        size_t pops = 0;
        for (;;) {
            const bool can_route = !heap_.empty();
            if (can_route && (fifo_.empty() || p_[heap_.top().second].y > piled_at - spacing_)) {
                const uint32_t u = heap_.top().second;
                heap_.pop();
                in_heap_[u] = 0;
                route(u);
                if ((++pops & 0xffff) == 0 && ctx_) ctx_->check_cancel();
            } else if (!fifo_.empty()) {
                steps_ += pile();
                piled_at = heap_.empty() ? -kInf : double(p_[heap_.top().second].y);
                if (ctx_) ctx_->check_cancel();
            } else {
                break;
            }
        }
        if (ctx_)
            ctx_->log(SNOWFX_LOG_INFO, "cover: stability routed " + std::to_string(pops) + " vertices, " +
                                           std::to_string(steps_) + " piling steps, " + std::to_string(falls_) +
                                           " falls; " + std::to_string(buried_) + " steep vertices buried by settled snow; " +
                                           std::to_string(unplaced_) + " kg that slid in under a shelter found no open place");
        // Each node's loose snow, spread evenly over its vertices; on a
        // sheltered node, as repose cones around where the falls landed.
        std::stable_sort(landings_.begin(), landings_.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        size_t next_landing = 0;
        std::vector<Landing> here;
        std::vector<uint32_t> members;
        Settled out;
        std::vector<double> foreign(surfaces_.size(), 0.0);
        for (size_t i = 0; i < g_.size(); ++i) {
            foreign[g_.surface[i]] += foreign_[i];
            CoveredSurface& c = surfaces_[g_.surface[i]];
            const uint32_t o = g_.offset[g_.surface[i]];
            here.clear();
            for (; next_landing < landings_.size() && landings_[next_landing].first == i; ++next_landing)
                here.push_back({landings_[next_landing].second.vertex - o, landings_[next_landing].second.kg});
            if (!(loose_[i] > 0) || !(g_.area[i] > 0)) continue;
            if (kind_[i] == kSheltered && !here.empty()) {
                members.assign(g_.member.begin() + g_.member_start[i], g_.member.begin() + g_.member_start[i + 1]);
                for (uint32_t& v : members) v -= o;
                pile_at_landings(c, members, here, loose_[i], slope_, density_);
                continue;
            }
            const double dt = loose_[i] / (density_ * g_.area[i]);
            for (uint32_t k = g_.member_start[i]; k < g_.member_start[i + 1]; ++k) c.thickness[g_.member[k] - o] += dt;
        }
        for (size_t si = 0; si < surfaces_.size(); ++si) surfaces_[si].landed_kg += foreign[si], out.landed_kg += foreign[si];
        out.left_kg = left_;
        return out;
    }

private:
    double top(uint32_t i) const { return hfix_[i] + loose_[i] / k_[i]; }
    // The height loose snow next to i is measured against: the snow top where
    // snow rests, the surface where it slides or falls.
    double level(uint32_t i) const { return rests(i) ? top(i) : double(p_[i].y); }
    bool rests(uint32_t i) const { return kind_[i] == kHolding || kind_[i] == kSheltered; }
    bool full(uint32_t i) const { return rests(i) && top(i) >= cap_[i]; }
    // Can loose snow next to it slide or spread onto it?
    bool takes(uint32_t i) const { return (kind_[i] == kHolding && !full(i)) || kind_[i] == kShedding || kind_[i] == kFree; }
    bool negligible(double m) const { return !(m > min_move_); }

    // Height of free space above a point: to the first surface above, or the
    // point itself when that surface is seen from behind (inside a solid).
    double clearance(const glm::vec3& q) const {
        core::RayHit h = scene_.intersect(q + glm::vec3(0, float(lift_), 0), glm::vec3(0, 1, 0), 0.0f, 1e30f);
        if (!h.hit) return kInf;
        if (h.geometric_normal.y > 0) return q.y;
        return q.y + lift_ + h.t;
    }

    // Moves m (kg) of loose snow from a to b, with its share of foreign snow;
    // all of it is foreign once it has changed targets.
    void move(uint32_t a, uint32_t b, double m) {
        const double f = loose_[a] > 0 ? foreign_[a] * std::min(1.0, m / loose_[a]) : 0.0;
        loose_[a] = std::max(0.0, loose_[a] - m);  // rounding only: m <= loose by construction
        foreign_[a] = std::max(0.0, foreign_[a] - f);
        loose_[b] += m;
        foreign_[b] += g_.surface[a] == g_.surface[b] ? f : m;
        touched(b);
    }
    void leave(uint32_t a, double m) {
        const double f = loose_[a] > 0 ? foreign_[a] * std::min(1.0, m / loose_[a]) : 0.0;
        loose_[a] = std::max(0.0, loose_[a] - m);
        foreign_[a] = std::max(0.0, foreign_[a] - f);
        left_ += m;
    }

    // Vertex i changed: it and its resting neighbours with loose snow may be unstable.
    void touched(uint32_t i) {
        queue(i);
        for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1]; ++k) queue(g_.nb[k]);
    }
    void queue(uint32_t i) {
        if (negligible(loose_[i])) return;
        if (rests(i)) {
            if (!queued_[i]) queued_[i] = 1, fifo_.push_back(i);
        } else if (kind_[i] != kBlocked && !in_heap_[i]) {
            in_heap_[i] = 1, heap_.push({p_[i].y, i});
        }
    }
    bool can_bury(uint32_t u) const { return kind_[u] == kShedding && cap_[u] > p_[u].y; }
    void bury(uint32_t u) {
        kind_[u] = kHolding;
        ++buried_;
        hfix_[u] = p_[u].y;  // its own (thin, cohesive) layer is not counted in the top
        touched(u);
    }

    // --- falling ------------------------------------------------------------------
    // Horizontal direction snow leaves vertex u by: its normal's, or outward
    // across a free mesh boundary, or none (straight below a tip).
    glm::dvec2 outward(uint32_t u) const {
        glm::dvec2 out(normal_[u].x, normal_[u].z);
        if (glm::length(out) > 1e-3) return glm::normalize(out);
        return g_.boundary_out[u];
    }

    // Where snow falling from u lands (a fine vertex, global id), or kLeft.
    // `dynamic`: also refuse full vertices and, on u's own target, snow tops
    // standing above the start (the state of the piles at this moment).
    int64_t landing(uint32_t u, glm::dvec2 out, bool dynamic) const {
        return landing_from(u, fall_origin(kind_[u] == kFree ? from_[u] : p_[u], out), dynamic);
    }
    int64_t landing_from(uint32_t u, const glm::vec3& origin, bool dynamic) const {
        glm::vec3 o = origin;
        for (int tries = 0; tries < 8; ++tries) {
            core::RayHit h = scene_.intersect(o, glm::vec3(0, -1, 0), 0.0f, 1e30f);
            if (!h.hit || h.geometry >= surfaces_.size()) return kLeft;
            const uint32_t first = g_.offset[h.geometry];
            const bool same = h.geometry == g_.surface[u];
            const uint32_t* t = &surfaces_[h.geometry].indices[size_t(h.triangle) * 3];
            const float w[3] = {1 - h.u - h.v, h.u, h.v};
            int best = -1;
            for (int k = 0; k < 3; ++k) {  // the nearest vertex lower than u that can take snow
                const uint32_t i = g_.node_of[first + t[k]];
                // Lower than u; on another target (resting on this one) level with it will do.
                const bool lower = same ? p_[i].y < p_[u].y : p_[i].y <= origin.y;
                if (kind_[i] == kBlocked || kind_[i] == kFree || !lower) continue;
                // On its own target, not onto snow standing above the edge (that
                // snow would bury it): every move on one surface goes downhill,
                // so snow cannot cycle between an edge and the pile below it.
                if (dynamic && (full(i) || (same && !(level(i) < origin.y)))) continue;
                if (best < 0 || w[k] > w[best]) best = k;
            }
            if (best >= 0) return int64_t(first + t[best]);
            // Only the surface around u itself, or nothing that takes snow: go on below it.
            o.y -= h.t + float(lift_);
        }
        return kLeft;
    }

    // Where a fall from point q leaves along `out` starts. Beyond an edge, just
    // above it: a base edge resting on the ground lands on it. Straight below
    // a tip (no outward direction), just below.
    glm::vec3 fall_origin(const glm::vec3& q, glm::dvec2 out) const {
        const bool beyond = glm::length(out) > 0.5;
        return q + glm::vec3(float(out.x), 0, float(out.y)) * float(0.5 * spacing_) +
               glm::vec3(0, float(beyond ? lift_ : -lift_), 0);
    }
    // Where snow that reaches free node i falls from, and where it lands: from
    // where it came over the node's rim (its spill member, cluster_graph.h); if
    // that fall leaves the scene, from the first of its representative and its
    // other members whose fall lands. The node is a patch about the depth
    // across, so where in it the snow goes over is known to that size only; a
    // patch under an eave can reach over the post that holds the eave up, and
    // a ray from there meets the post, not the ground around it (issue 25: 0.16
    // kg left the scene of CoverFall.MassBalanceAcrossTargetsAndTheGround).
    void free_fall(uint32_t i) {
        const glm::dvec2 out = outward(i);
        land_[i] = landing(i, out, false);
        if (land_[i] != kLeft) return;
        const CoveredSurface& c = surfaces_[g_.surface[i]];
        const uint32_t o = g_.offset[g_.surface[i]];
        from_[i] = p_[i];
        land_[i] = landing(i, out, false);
        for (uint32_t k = g_.member_start[i]; k < g_.member_start[i + 1] && land_[i] == kLeft; ++k) {
            from_[i] = c.positions[g_.member[k] - o];
            land_[i] = landing(i, out, false);
        }
        if (land_[i] != kLeft) return;
        from_[i] = spill_[i], land_[i] = kLeft;
    }

    // Falls of every vertex that snow leaves by falling (free ones), at once.
    void precompute_falls() {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, land_.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                if (kind_[i] != kFree) continue;
                bool entered = loose_[i] > 0;  // snow reaches a free vertex from a neighbour that carries it
                for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1] && !entered; ++k) entered = kind_[g_.nb[k]] != kFree;
                if (entered) free_fall(uint32_t(i));
            }
        });
    }

    // Snow leaving vertex u by falling (outward along `out`).
    void fall(uint32_t u, glm::dvec2 out, double m, bool cached) {
        if (rests(u) && !(glm::length(out) > 0.5)) return overflow(u, m);
        ++falls_;
        int64_t to = kUnknown;
        if (cached) {
            if (land_[u] == kUnknown) land_[u] = landing(u, out, false);
            to = land_[u];
            // The cached ray ignored the piles: recheck the vertex it chose.
            if (to >= 0) {
                const uint32_t n = g_.node_of[to];
                if (full(n) || (g_.surface[n] == g_.surface[u] && !(level(n) < p_[u].y))) to = landing(u, out, true);
            }
        } else {
            to = landing(u, out, true);
        }
        deliver(u, to, m, fall_origin(kind_[u] == kFree ? from_[u] : p_[u], out).y, out);
    }

    // Snow leaving u slid in under a shelter: u is under a blocked sky and
    // carries snow (a free node's snow came over its rim from a neighbour
    // that faces up, and falls from there: from directly above what it
    // lands on).
    bool slid_in(uint32_t u) const { return dark_[u] && kind_[u] != kFree; }

    // A fall from u comes to rest on node n at fine vertex f (global id):
    // on a sheltered node where it landed (fall_landing.h).
    void land(uint32_t u, uint32_t n, uint32_t f, double m) {
        if (kind_[n] == kSheltered) landings_.push_back({n, Landing{f, m}});
        move(u, n, m);
    }

    // Snow a full resting node cannot hold (it stands up to the overhang
    // above it, and nothing lower beside it has room: a crevice full to the
    // brim). It does not fall through the node's own support (a ray from
    // under an upward face runs through the host, and the snow landed under
    // it, under a blocked sky: issue 25, 0.011 kg on the dragon): the
    // holding neighbours whose tops are lower take what fits under their
    // clearance and their top, in order; what none takes has no place on the
    // targets (it stays against the overhang, above the brim) and leaves.
    void overflow(uint32_t u, double m) {
        for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1] && !negligible(m); ++k) {
            const uint32_t w = g_.nb[k];
            if (kind_[w] != kHolding || full(w) || !(top(w) < top(u))) continue;
            const double room = std::min(k_[w] * (cap_[w] - top(w)), k_[w] * (top(u) - top(w)));
            const double part = std::clamp(room, 0.0, std::min(m, loose_[u]));
            if (part > 0) move(u, w, part), m -= part;
        }
        if (m > 0) leave(u, std::min(m, loose_[u]));
    }

    // Snow falling from u (from height `height`, along `out`) reaches fine
    // vertex f (global id; kLeft: nothing). A sheltered vertex does not keep
    // a fall from a vertex that is itself under a blocked sky (that snow slid
    // in under the shelter, it did not fall from the sky): it passes on a
    // spacing beyond f along the fall (or f's own outward direction) and falls
    // again from there, until it lands where it may rest or leaves the scene.
    // Where none turns up in kPassOn steps it stays where it last landed
    // (counted: unplaced_).
    void deliver(uint32_t u, int64_t f, double m, float height, glm::dvec2 out) {
        for (int step = 0;; ++step) {
            if (f < 0) return leave(u, m);
            const uint32_t n = g_.node_of[f];
            if (!(slid_in(u) && kind_[n] == kSheltered)) return land(u, n, uint32_t(f), m);
            glm::dvec2 dir = glm::length(out) > 0.5 ? out : outward(n);
            if (!(glm::length(dir) > 0.5)) dir = outward(u);
            if (step + 1 >= kPassOn || !(glm::length(dir) > 0.5)) {
                unplaced_ += m;
                return land(u, n, uint32_t(f), m);
            }
            const glm::vec3 q = surfaces_[g_.surface[n]].positions[f - g_.offset[g_.surface[n]]];
            height = std::max(height, float(top(n) + lift_));
            out = dir;
            f = landing_from(u, glm::vec3(q.x + float(dir.x * spacing_), height, q.z + float(dir.y * spacing_)), true);
        }
    }

    // --- 1. routing ----------------------------------------------------------------
    void route(uint32_t u) {
        const double m = loose_[u];
        if (negligible(m) || rests(u) || kind_[u] == kBlocked) return;
        if (kind_[u] == kFree) return fall(u, outward(u), m, true);
        const double y = p_[u].y;
        // Receivers: lower surfaces (take anything) and lower snow tops (up to y).
        double wsum = 0;
        for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
            const uint32_t w = g_.nb[k];
            const double drop = y - level(w);
            if (takes(w) && drop > 0) wsum += drop / g_.dist[k];
        }
        if (wsum > 0) {
            // Shares by drop per distance; a holding receiver capped at its room,
            // the rest to the lower surfaces in the same proportions.
            double capped_rest = 0, uncapped = 0;
            parts_.clear();
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                const double drop = y - level(w);
                if (!takes(w) || !(drop > 0)) continue;
                const double share = m * (drop / g_.dist[k]) / wsum;
                const double part = kind_[w] == kHolding ? std::min(share, k_[w] * std::min(drop, cap_[w] - top(w))) : share;
                if (kind_[w] == kHolding) capped_rest += share - part;
                else uncapped += share;
                parts_.push_back({w, part});
            }
            if (uncapped > 0)
                for (auto& [w, part] : parts_)
                    if (kind_[w] != kHolding) part += capped_rest * part / uncapped;
            for (const auto& [w, part] : parts_)
                if (part > 0) move(u, w, std::min(part, loose_[u]));
            // With a surface below to take the rest, what is left is rounding.
            if (uncapped > 0 && loose_[u] > 0)
                for (auto it = parts_.rbegin(); it != parts_.rend(); ++it)
                    if (kind_[it->first] != kHolding) {
                        move(u, it->first, loose_[u]);
                        break;
                    }
        }
        const double left = loose_[u];
        if (!(left > 0)) return;
        // Left over, nothing lower takes it: buried by the snow around, or it falls.
        if (can_bury(u)) {
            bool sheltered_below = false;
            for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kHolding && top(w) >= y - 1e-6 * spacing_) return bury(u);
                sheltered_below |= (kind_[w] == kSheltered || kind_[w] == kBlocked) && p_[w].y < y;
            }
            // The way down leads in under a shelter: the snow stops here, against
            // it, instead of falling onto the sheltered ground just below;
            // unless it is under the shelter already (it slid there, it did
            // not fall there from above): then it falls on (deliver).
            if (sheltered_below && !dark_[u] && !(glm::length(g_.boundary_out[u]) > 0)) return bury(u);
        }
        fall(u, outward(u), left, false);
    }

    // --- 2. piling -----------------------------------------------------------------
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

    // Brings resting vertex v to the stable state (see the top of the file).
    void settle(uint32_t v) {
        if (!rests(v) || negligible(loose_[v])) return;
        // Rising shedding neighbours the snow has reached are buried.
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
            const uint32_t u = g_.nb[k];
            if (p_[u].y >= p_[v].y && top(v) > p_[u].y && can_bury(u)) bury(u);
        }
        // Above its clearance (a crevice filled up): the excess leaves, to the
        // lowest neighbour with room, or else it falls from below v.
        if (!negligible(k_[v] * (top(v) - cap_[v]))) {
            uint32_t low = v;
            double lowest = kInf;
            for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (!takes(w) || !(level(w) < top(v))) continue;
                if (level(w) < lowest) lowest = level(w), low = w;
            }
            const double m = std::min(loose_[v], k_[v] * (top(v) - std::max(cap_[v], hfix_[v])));
            // A holding neighbour takes what fits under its own clearance; the
            // rest (a crevice full to the brim) falls.
            const double room = low == v ? 0.0 : kind_[low] == kHolding ? k_[low] * (cap_[low] - top(low)) : m;
            const double taken = std::clamp(room, 0.0, m);
            if (taken > 0) move(v, low, taken);
            if (m - taken > 0) fall(v, glm::dvec2(0), m - taken, false);
            touched(v);
        }
        // Free boundary: half a spacing of repose slope above its layer, the rest falls.
        if (glm::length(g_.boundary_out[v]) > 0) {
            const double allowed = hfix_[v] + slope_ * 0.5 * spacing_;
            if (!negligible(k_[v] * (top(v) - allowed))) {
                fall(v, g_.boundary_out[v], std::min(loose_[v], k_[v] * (top(v) - allowed)), false);
                touched(v);
            }
        }
        for (uint32_t k = g_.tri_start[v]; k < g_.tri_start[v + 1]; ++k) relax_triangle(g_.tri[k]);
        for (uint32_t k = g_.nb_start[v]; k < g_.nb_start[v + 1]; ++k) relax_edge(v, g_.nb[k], g_.hdist[k]);
    }

    // The edge condition: top(v) <= level(w) + tan(repose) * distance.
    void relax_edge(uint32_t v, uint32_t w, double d) {
        if (!takes(w) || negligible(loose_[v])) return;
        // Snow stands against a shedding or free neighbour that rises (a wall);
        // it spills only over one that falls away (a rim).
        if (kind_[w] != kHolding && !(p_[w].y < p_[v].y)) return;
        const double excess = top(v) - level(w) - slope_ * d * (1 + kTol);
        if (!(excess > 0)) return;
        const double target = slope_ * d * (1 - kTol);
        double m;
        if (kind_[w] == kHolding) {
            // Share so that both tops end one repose step apart, w within its clearance.
            m = (top(v) - top(w) - target) / (1 / k_[v] + 1 / k_[w]);
            m = std::min(m, k_[w] * (cap_[w] - top(w)));
        } else {
            m = k_[v] * (top(v) - (p_[w].y + target));  // spills over the rim; slides or falls on
        }
        m = std::min({m, loose_[v], k_[v] * (top(v) - hfix_[v])});
        if (negligible(m)) return;
        move(v, w, m);
        touched(v);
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
        if (!(gain > 0) || negligible(lose)) return;
        // What the donors give, shared among the receivers in proportion (as moves,
        // so foreign snow keeps its share).
        for (int i = 0; i < 3; ++i) {
            if (!(dm[i] < 0)) continue;
            for (int j = 0; j < 3; ++j)
                if (dm[j] > 0) move(v[i], v[j], -dm[i] * (dm[j] / gain));
        }
        for (int i = 0; i < 3; ++i) touched(v[i]);
    }

    std::vector<CoveredSurface>& surfaces_;
    const core::RayScene& scene_;
    const Context* ctx_;
    const ClusterGraph& g_;
    const double slope_, density_, spacing_, lift_;
    std::vector<glm::vec3> p_, spill_, from_, normal_;  // from_: where a free node's snow falls from
    std::vector<uint8_t> kind_, dark_, queued_, in_heap_;  // dark_: the whole fall cone blocked
    std::vector<double> k_, hfix_, cap_, loose_, foreign_;
    std::vector<int64_t> land_;
    std::priority_queue<std::pair<float, uint32_t>> heap_;  // highest first; ties: larger index first
    std::deque<uint32_t> fifo_;
    std::vector<std::pair<uint32_t, double>> parts_;
    std::vector<std::pair<uint32_t, Landing>> landings_;  // (sheltered node, where a fall rested on it)
    double left_ = 0, min_move_ = 0, unplaced_ = 0;
    size_t buried_ = 0, steps_ = 0, falls_ = 0;
};

}  // namespace

Settled settle_on(const ClusterGraph& g, std::vector<CoveredSurface>& surfaces, const core::RayScene& scene,
                  const CoverSettings& s, double spacing, double scene_scale,
                  const std::vector<std::vector<double>>& loose_kg, const Context* ctx) {
    if (ctx) ctx->progress("cover: stability", 0.0);
    Settler settler(g, surfaces, scene, s, spacing, scene_scale, ctx);
    const Settled out = settler.run(loose_kg);
    if (ctx) ctx->progress("cover: stability", 1.0);
    return out;
}

Settled settle_loose_snow(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                          double spacing, double scene_scale, std::vector<std::vector<double>> loose_kg,
                          const Context* ctx) {
    const ClusterGraph g = build_clusters(surfaces, retention_radius(s, spacing));  // as apply_stability
    return settle_on(g, surfaces, scene, s, spacing, scene_scale, loose_kg, ctx);
}

}  // namespace snowfx::plugin::cover
