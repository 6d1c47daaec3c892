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
//      it is not buried for leading in under a shelter: it falls on; and
//      it is buried at all only if open straight up (a foot line in the
//      ground, not a pocket under an overhang). Snow there never stays as
//      a residue too small to move: it moves on.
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
#include "cover/settler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace snowfx::plugin::cover {
namespace settling {

Settler::Settler(const ClusterGraph& g, std::vector<CoveredSurface>& surfaces, const core::RayScene& scene,
        const CoverSettings& s, double spacing, double scene_scale, const Context* ctx)
    : surfaces_(surfaces), scene_(scene), ctx_(ctx), g_(g), slope_(std::tan(glm::radians(s.repose_deg))),
      density_(s.density), spacing_(spacing), lift_(1e-5 * scene_scale) {
    const size_t nn = g_.size();
    p_.resize(nn), spill_.resize(nn), dark_.resize(nn), up_open_.assign(nn, 0), from_.resize(nn), normal_.resize(nn), kind_.resize(nn), k_.resize(nn), hfix_.resize(nn), cap_.resize(nn);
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
            if (dark_[i] && kind_[i] == kShedding) {
                // The patch is about the depth across: open straight up only if every member is.
                bool all_open = true;
                for (uint32_t k = g_.member_start[i]; k < g_.member_start[i + 1] && all_open; ++k)
                    all_open = std::isinf(clearance(c.positions[g_.member[k] - o]));
                up_open_[i] = all_open;
            }
        }
    });
    // A free node's fall direction: its own normal's horizontal part plus
    // the mean downhill direction of the up-facing faces around it, which
    // its snow came off. Under a roof's eave or at the bottom of a coil's
    // end the free face looks straight down: the snow still leaves moving
    // outward, not straight down from under the host (issue 25).
    free_out_.assign(nn, glm::dvec2(0));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nn, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (kind_[i] != kFree) continue;
            glm::dvec2 down(0);
            double area = 0;
            for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1]; ++k) {
                const uint32_t w = g_.nb[k];
                if (kind_[w] == kFree) continue;
                down += g_.area[w] * glm::dvec2(g_.support[w].x, g_.support[w].z);
                area += g_.area[w];
            }
            glm::dvec2 out = glm::dvec2(normal_[i].x, normal_[i].z) + (area > 0 ? down / area : glm::dvec2(0));
            free_out_[i] = glm::length(out) > 1e-3 ? glm::normalize(out) : g_.boundary_out[i];
        }
    });
}

Settled Settler::run(const std::vector<std::vector<double>>& loose_kg) {
    double total = 0;
    for (const auto& l : loose_kg)
        for (double m : l) total += std::max(m, 0.0);
    min_move_ = std::max(1e-12 * total, 1e-3 * spacing_ * density_ * spacing_ * spacing_);
    for (size_t si = 0; si < surfaces_.size(); ++si)
        for (size_t v = 0; v < loose_kg[si].size(); ++v)
            if (loose_kg[si][v] > 0) loose_[g_.node_of[g_.offset[si] + v]] += loose_kg[si][v];
    route_kg_.assign(loose_.size(), {});
    for (uint32_t i = 0; i < loose_.size(); ++i)
        if (dark_[i]) route_kg_[i][size_t(SnowRoute::stayed)] = loose_[i];
    for (auto& c : surfaces_) c.dark_routes.clear();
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
                                       std::to_string(unplaced_) + " kg that slid in under a shelter found no open place (it left the scene)");
    // Each node's loose snow, spread evenly over its vertices; on a
    // sheltered node, as repose cones around where the falls landed.
    std::stable_sort(landings_.begin(), landings_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t next_landing = 0;
    std::vector<Landing> here;
    std::vector<uint32_t> members;
    std::vector<double> before;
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
        members.assign(g_.member.begin() + g_.member_start[i], g_.member.begin() + g_.member_start[i + 1]);
        for (uint32_t& v : members) v -= o;
        if (dark_[i]) {
            before.clear();
            for (uint32_t v : members) before.push_back(c.thickness[v]);
        }
        if (kind_[i] == kSheltered && !here.empty()) {
            pile_at_landings(c, members, here, loose_[i], slope_, density_);
        } else {
            const double dt = loose_[i] / (density_ * g_.area[i]);
            for (uint32_t v : members) c.thickness[v] += dt;
        }
        if (dark_[i]) record_routes(c, i, members, before);
    }
    for (size_t si = 0; si < surfaces_.size(); ++si) surfaces_[si].landed_kg += foreign[si], out.landed_kg += foreign[si];
    out.left_kg = left_;
    return out;
}

double Settler::clearance(const glm::vec3& q) const { return clearance_above(scene_, q, lift_); }

void Settler::move(uint32_t a, uint32_t b, double m, SnowRoute route) {
    const double f = loose_[a] > 0 ? foreign_[a] * std::min(1.0, m / loose_[a]) : 0.0;
    if (dark_[a]) take_routes(a, m);
    loose_[a] = std::max(0.0, loose_[a] - m);  // rounding only: m <= loose by construction
    foreign_[a] = std::max(0.0, foreign_[a] - f);
    loose_[b] += m;
    foreign_[b] += g_.surface[a] == g_.surface[b] ? f : m;
    if (dark_[b]) route_kg_[b][size_t(route)] += m;
    touched(b);
}

void Settler::take_routes(uint32_t a, double m) {
    const double keep = loose_[a] > 0 ? std::max(0.0, 1.0 - m / loose_[a]) : 0.0;
    for (double& r : route_kg_[a]) r *= keep;
}

void Settler::record_routes(CoveredSurface& c, uint32_t i, const std::vector<uint32_t>& members,
                            const std::vector<double>& before) {
    double routed = 0;
    for (double r : route_kg_[i]) routed += r;
    for (size_t j = 0; j < members.size(); ++j) {
        const double kg = (c.thickness[members[j]] - before[j]) * c.area[members[j]] * density_;
        if (!(kg > 0)) continue;
        RoutedSnow rs;
        rs.vertex = members[j];
        for (size_t r = 0; r < kSnowRoutes; ++r) rs.kg[r] = routed > 0 ? kg * route_kg_[i][r] / routed : 0.0;
        if (!(routed > 0)) rs.kg[size_t(SnowRoute::stayed)] = kg;
        c.dark_routes.push_back(rs);
    }
}

void Settler::leave(uint32_t a, double m) {
    const double f = loose_[a] > 0 ? foreign_[a] * std::min(1.0, m / loose_[a]) : 0.0;
    if (dark_[a]) take_routes(a, m);
    loose_[a] = std::max(0.0, loose_[a] - m);
    foreign_[a] = std::max(0.0, foreign_[a] - f);
    left_ += m;
}

void Settler::touched(uint32_t i) {
    queue(i);
    for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1]; ++k) queue(g_.nb[k]);
}

void Settler::queue(uint32_t i) {
    if (negligible(loose_[i]) && !must_move(i)) return;
    if (rests(i)) {
        if (!queued_[i]) queued_[i] = 1, fifo_.push_back(i);
    } else if (kind_[i] != kBlocked && !in_heap_[i]) {
        in_heap_[i] = 1, heap_.push({p_[i].y, i});
    }
}

void Settler::bury(uint32_t u) {
    kind_[u] = kHolding;
    ++buried_;
    hfix_[u] = p_[u].y;  // its own (thin, cohesive) layer is not counted in the top
    touched(u);
}

}  // namespace settling

using settling::Settler;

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
