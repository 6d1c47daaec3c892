// The settle's stable state measured from its result (settle.cpp, top
// comment), at the settle's own scale: over the settling graph's nodes
// (cluster_graph.h), not the fine mesh's edges. A node's loose snow is spread
// evenly over its vertices, so on a fine edge inside a node, or between
// members of two nodes nearer than their representatives, the top may step
// by up to tan(repose) * the node's diameter without the settle's rule being
// broken; the rule is between nodes, at the representatives' horizontal
// distance, and that is what is measured here.
//
// A node's class from the surface (as the settler decides it, without the
// clearance rays: for scenes without a solid above the snow): free (support
// y < 0.05), shedding (tilt above repose - 5 deg), holding (open sky and
// unmasked somewhere in the node), sheltered (the whole fall cone blocked:
// snow does not spread onto it by design, not measured). Its snow top:
// representative's y + (snow mass / density) / (area * support y).
#pragma once

#include "cover/cluster_graph.h"
#include "cover/coverage.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace snowfx::test {

struct ReposeState {
    size_t checked = 0;     // holding node edges (and rims) next to a node with loose snow
    size_t full = 0;        // edges to a resting neighbour up to its clearance (not checked: it takes nothing)
    size_t above = 0;       // of them, standing above tan(repose) (1 + tol) beyond the settler's smallest move
    double worst = 0;       // largest excess above the line (m), loose snow only
    size_t triangles = 0, steep_triangles = 0;  // node triangles carrying loose snow, and steeper than the limit
    double worst_gradient = 0;                  // largest snow-top gradient of those (tan)
    // The offending node edges (v, w) and triangles (three nodes), for a failure message.
    std::vector<std::pair<uint32_t, uint32_t>> above_edges;
    std::vector<std::array<uint32_t, 3>> steep;
};

// buried: a shedding node carrying loose snow: the settler buries a steep
// patch once the pile beside it stands above it (settle_pile.cpp), and from
// then on it is part of the pile's bed: the snow on it is free to move and
// is measured as on a holding node (top = its surface + loose depth).
enum class NodeClass { free, shedding, holding, sheltered, buried };

struct NodeTops {
    std::vector<NodeClass> cls;
    std::vector<double> top, loose_depth, k, y;  // m, m, kg per m of depth, m
    std::vector<glm::dvec3> p;                   // representatives
    std::vector<double> cap;                     // clearance above the representative (y of the surface above; inf: none)
    // Rests (the snow on it is measured): holding or buried.
    bool rests(size_t i) const { return cls[i] == NodeClass::holding || cls[i] == NodeClass::buried; }
};

// `fixed[si][v]`: the thickness under the loose snow (before settling).
// `cap_fine` (per global fine vertex, optional): the clearance above it, as
// the settler's clearance ray finds it. `buried_kg`: a shedding node with
// more loose snow than this is buried (default: none is).
inline NodeTops node_tops(const plugin::cover::ClusterGraph& g, const std::vector<plugin::cover::CoveredSurface>& surfaces,
                          const std::vector<std::vector<double>>& fixed, double repose_deg, double density,
                          const std::vector<double>* cap_fine = nullptr, double buried_kg = HUGE_VAL) {
    const double cos_hold = std::cos((repose_deg - 5) * glm::pi<double>() / 180.0);
    NodeTops t;
    const size_t n = g.size();
    t.cls.resize(n), t.p.resize(n), t.top.resize(n), t.loose_depth.resize(n), t.k.resize(n), t.y.resize(n), t.cap.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const auto& c = surfaces[g.surface[i]];
        const uint32_t o = g.offset[g.surface[i]];
        double mass = 0, fixed_mass = 0, open = 0, unmasked = 0;
        for (uint32_t k = g.member_start[i]; k < g.member_start[i + 1]; ++k) {
            const uint32_t v = g.member[k] - o;
            mass += c.thickness[v] * c.area[v] * density;
            fixed_mass += fixed[g.surface[i]][v] * c.area[v] * density;
            open = std::max(open, double(c.exposure[v]));
            unmasked = std::max(unmasked, double(c.mask[v]));
        }
        const double up = g.support[i].y, area = g.area[i];
        t.p[i] = c.positions[g.rep[i] - o];
        t.y[i] = t.p[i].y;
        t.k[i] = density * area * std::max(up, 0.2);
        t.top[i] = t.y[i] + (area > 0 && up > 0.2 ? mass / (density * area * up) : 0.0);
        t.loose_depth[i] = t.k[i] > 0 ? std::max(0.0, mass - fixed_mass) / t.k[i] : 0.0;
        t.cls[i] = !(area > 0) || up < plugin::cover::kFacesUp ? NodeClass::free
                   : up < cos_hold                             ? NodeClass::shedding
                   : open > 0 && unmasked > 0                  ? NodeClass::holding
                                                               : NodeClass::sheltered;
        t.cap[i] = cap_fine ? (*cap_fine)[g.rep[i]] : HUGE_VAL;
        if (t.cls[i] == NodeClass::shedding && t.loose_depth[i] * t.k[i] > buried_kg) {
            t.cls[i] = NodeClass::buried;
            t.top[i] = t.y[i] + t.loose_depth[i];  // settle.cpp's bury: its own layer is not counted
        }
    }
    return t;
}

// Every holding node with loose snow against each neighbour that takes snow:
// a holding one's top, a lower shedding or free one's surface (a rim; a
// rising one is a wall the pile leans on), plus tan(repose) (1 + tol) times
// their horizontal distance. `min_move` (kg): moves below it are not made,
// which leaves up to min_move (1 / k_v + 1 / k_w) of depth. Node triangles of
// holding nodes that all carry loose snow above their host (so the settler's
// triangle rule is not limited by a fixed layer): gradient <= tan (1 + tol).
inline ReposeState repose_state(const plugin::cover::ClusterGraph& g, const NodeTops& t, double repose_deg, double tol,
                                double min_move) {
    const double s = std::tan(repose_deg * glm::pi<double>() / 180.0);
    ReposeState r;
    for (uint32_t v = 0; v < g.size(); ++v) {
        if (!t.rests(v) || !(t.loose_depth[v] * t.k[v] > min_move)) continue;
        for (uint32_t q = g.nb_start[v]; q < g.nb_start[v + 1]; ++q) {
            const uint32_t w = g.nb[q];
            double level;
            const double allowance = min_move * (1 / t.k[v] + (t.k[w] > 0 ? 1 / t.k[w] : 0.0));
            if (t.rests(w) && t.top[w] >= t.cap[w] - allowance) {
                ++r.full;  // w stands up to the overhang above it: it takes no more (the settler's takes())
                continue;
            } else if (t.rests(w)) level = t.top[w];
            else if ((t.cls[w] == NodeClass::shedding || t.cls[w] == NodeClass::free) && t.y[w] < t.y[v]) level = t.y[w];
            else continue;
            ++r.checked;
            const double excess = std::min(t.top[v] - level - s * g.hdist[q] * (1 + tol), t.loose_depth[v]);
            r.worst = std::max(r.worst, excess);
            if (excess > allowance) ++r.above, r.above_edges.push_back({v, w});
        }
    }
    for (size_t f = 0; f + 2 < g.tris.size(); f += 3) {
        const uint32_t* n = &g.tris[f];
        bool ok = true;
        double K = 0, KH = 0;
        for (int i = 0; i < 3; ++i) {
            ok &= t.rests(n[i]) && t.loose_depth[n[i]] * t.k[n[i]] > min_move;
            K += t.k[n[i]], KH += t.k[n[i]] * t.top[n[i]];
        }
        for (int i = 0; i < 3 && ok; ++i) ok &= t.y[n[i]] < KH / K;  // no fixed host above the mean top
        if (!ok) continue;
        const glm::dvec3 &p0 = t.p[n[0]], &p1 = t.p[n[1]], &p2 = t.p[n[2]];
        const double e1x = p1.x - p0.x, e1z = p1.z - p0.z, e2x = p2.x - p0.x, e2z = p2.z - p0.z;
        const double det = e1x * e2z - e1z * e2x;
        if (!(std::abs(0.5 * det) > 0.05 * 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0)))) continue;  // edge-on
        const double d1 = t.top[n[1]] - t.top[n[0]], d2 = t.top[n[2]] - t.top[n[0]];
        const double grad = std::hypot((d1 * e2z - e1z * d2) / det, (e1x * d2 - e2x * d1) / det);
        // The smallest move (a depth of min_move / k at one node) tilts the
        // top plane by that depth over the node's altitude in the projected
        // triangle; the smallest altitude is |det| over the longest edge.
        const double hmin = std::abs(det) / std::max({std::hypot(e1x, e1z), std::hypot(e2x, e2z), std::hypot(e2x - e1x, e2z - e1z)});
        const double kmin = std::min({t.k[n[0]], t.k[n[1]], t.k[n[2]]});
        r.worst_gradient = std::max(r.worst_gradient, grad);
        if (grad > s * (1 + tol) + 3 * min_move / kmin / hmin) ++r.steep_triangles, r.steep.push_back({n[0], n[1], n[2]});
        ++r.triangles;
    }
    return r;
}

}  // namespace snowfx::test
