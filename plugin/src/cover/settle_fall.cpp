// The settler (settler.h, the model at the top of settle.cpp): falling and routing.
// Snow leaves a vertex downhill (routing, highest vertex first) or over an
// edge and straight down (falling); the fall rays are cast for all vertices
// at once, the moves are serial.
#include "cover/settler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover::settling {

glm::dvec2 Settler::outward(uint32_t u) const {
    if (kind_[u] == kFree) return free_out_[u];
    glm::dvec2 out(normal_[u].x, normal_[u].z);
    if (glm::length(out) > 1e-3) return glm::normalize(out);
    return g_.boundary_out[u];
}

int64_t Settler::landing(uint32_t u, glm::dvec2 out, bool dynamic) const {
    return landing_from(u, fall_origin(kind_[u] == kFree ? from_[u] : p_[u], out), out, dynamic);
}

int64_t Settler::landing_from(uint32_t u, const glm::vec3& origin, glm::dvec2 out, bool dynamic) const {
    glm::vec3 o = origin;
    for (int tries = 0; tries < 16; ++tries) {
        const core::RayHit h = vertical_ray(scene_, o, -1.0f);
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
            // A triangle across the drip line: the open side first (the fall
            // hit the ground at the drip line, to a spacing; a sheltered
            // vertex would lay its repose cone in under the overhang).
            const bool open = !dark_[i], best_open = best >= 0 && !dark_[g_.node_of[first + t[best]]];
            if (best < 0 || (open && !best_open) || (open == best_open && w[k] > w[best])) best = k;
        }
        if (best >= 0) return int64_t(first + t[best]);
        const glm::vec3 n = h.geometric_normal;
        if (!(n.y > 0)) {  // seen from behind: the ray started inside a solid; go on out of it
            o.y -= h.t + float(lift_);
            continue;
        }
        // Met from above, and nothing on it takes the snow: on downhill along it.
        glm::dvec2 dir(n.x, n.z);
        if (glm::length(dir) > 1e-3 * glm::length(glm::dvec3(n))) dir = glm::normalize(dir);
        else if (glm::length(out) > 0.5) dir = out;
        else return kLeft;
        o = glm::vec3(o.x + float(dir.x * spacing_), o.y - h.t + float(lift_), o.z + float(dir.y * spacing_));
    }
    return kLeft;
}

glm::vec3 Settler::fall_origin(const glm::vec3& q, glm::dvec2 out) const {
    const bool beyond = glm::length(out) > 0.5;
    return q + glm::vec3(float(out.x), 0, float(out.y)) * float(0.5 * spacing_) +
           glm::vec3(0, float(beyond ? lift_ : -lift_), 0);
}

void Settler::free_fall(uint32_t i) {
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

void Settler::precompute_falls() {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, land_.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (kind_[i] != kFree) continue;
            bool entered = loose_[i] > 0;  // snow reaches a free vertex from a neighbour that carries it
            for (uint32_t k = g_.nb_start[i]; k < g_.nb_start[i + 1] && !entered; ++k) entered = kind_[g_.nb[k]] != kFree;
            if (entered) free_fall(uint32_t(i));
        }
    });
}

void Settler::fall(uint32_t u, glm::dvec2 out, double m, bool cached) {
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
    deliver(u, to, m, fall_origin(kind_[u] == kFree ? from_[u] : p_[u], out), out);
}

void Settler::land(uint32_t u, uint32_t n, uint32_t f, double m, SnowRoute route) {
    if (kind_[n] == kSheltered) landings_.push_back({n, Landing{f, m}});
    move(u, n, m, route);
}

void Settler::overflow(uint32_t u, double m) {
    for (uint32_t k = g_.nb_start[u]; k < g_.nb_start[u + 1] && !negligible(m); ++k) {
        const uint32_t w = g_.nb[k];
        if (kind_[w] != kHolding || full(w) || !(top(w) < top(u))) continue;
        const double room = std::min(k_[w] * (cap_[w] - top(w)), k_[w] * (top(u) - top(w)));
        const double part = std::clamp(room, 0.0, std::min(m, loose_[u]));
        if (part > 0) move(u, w, part, SnowRoute::excess), m -= part;
    }
    if (m > 0) leave(u, std::min(m, loose_[u]));
}

void Settler::deliver(uint32_t u, int64_t f, double m, const glm::vec3& origin, glm::dvec2 out) {
    // Slid in: u is under a blocked sky, or the host stands straight above
    // where the fall starts (asked only when it matters: a sheltered landing).
    int slid = slid_in(u) ? 1 : -1;
    float height = origin.y;
    for (int step = 0;; ++step) {
        if (f < 0) return leave(u, m);
        const uint32_t n = g_.node_of[f];
        // An open patch's routes are not kept (nothing asks them): no ray.
        if (kind_[n] != kSheltered && !dark_[n]) return land(u, n, uint32_t(f), m, SnowRoute::fell_from_sky);
        if (slid < 0) slid = under_cover(origin) ? 1 : 0;
        if (!slid) return land(u, n, uint32_t(f), m, SnowRoute::fell_from_sky);
        if (kind_[n] != kSheltered) return land(u, n, uint32_t(f), m, SnowRoute::fell_from_shelter);
        glm::dvec2 dir = glm::length(out) > 0.5 ? out : outward(n);
        if (!(glm::length(dir) > 0.5)) dir = outward(u);
        if (step + 1 >= kPassOn || !(glm::length(dir) > 0.5)) {
            unplaced_ += m;
            return leave(u, m);
        }
        const glm::vec3 q = surfaces_[g_.surface[n]].positions[f - g_.offset[g_.surface[n]]];
        height = std::max(height, float(top(n) + lift_));
        out = dir;
        f = landing_from(u, glm::vec3(q.x + float(dir.x * spacing_), height, q.z + float(dir.y * spacing_)), dir, true);
    }
}

void Settler::route(uint32_t u) {
    const double m = loose_[u];
    if ((negligible(m) && !must_move(u)) || rests(u) || kind_[u] == kBlocked) return;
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
            if (part > 0) move(u, w, std::min(part, loose_[u]), SnowRoute::slid);
        // With a surface below to take the rest, what is left is rounding.
        if (uncapped > 0 && loose_[u] > 0)
            for (auto it = parts_.rbegin(); it != parts_.rend(); ++it)
                if (kind_[it->first] != kHolding) {
                    move(u, it->first, loose_[u], SnowRoute::slid);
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

}  // namespace snowfx::plugin::cover::settling
