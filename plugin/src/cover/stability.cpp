// Angle-of-repose stability. On a face of tilt theta, the retained fraction
// of the deposit is 1 below (repose - 5 deg), the dusting fraction above the
// repose angle, linear between. The rest slides: it follows the steepest
// descent over the surface's vertex graph to the first stable vertex (tilt
// below repose - 5 deg) and is deposited there; where there is no lower
// neighbour (an edge, a claw tip) it falls straight down from just beyond the
// edge onto whatever target lies below and keeps sliding there. Mass that
// reaches no target is lost and reported. Paths are traced in parallel but
// summed in source order, so the result does not depend on the thread count.
#include "cover/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover {
namespace {

struct Adjacency {
    std::vector<uint32_t> start, list;  // CSR
};

Adjacency adjacency(const CoveredSurface& c) {
    const size_t n = c.positions.size();
    std::vector<std::vector<uint32_t>> nb(n);
    for (size_t f = 0; f + 2 < c.indices.size(); f += 3)
        for (int e = 0; e < 3; ++e) {
            uint32_t a = c.indices[f + e], b = c.indices[f + (e + 1) % 3];
            nb[a].push_back(b), nb[b].push_back(a);
        }
    Adjacency adj;
    adj.start.resize(n + 1, 0);
    for (size_t v = 0; v < n; ++v) {
        std::sort(nb[v].begin(), nb[v].end());
        nb[v].erase(std::unique(nb[v].begin(), nb[v].end()), nb[v].end());
        adj.start[v + 1] = adj.start[v] + uint32_t(nb[v].size());
    }
    adj.list.reserve(adj.start[n]);
    for (auto& l : nb) adj.list.insert(adj.list.end(), l.begin(), l.end());
    return adj;
}

double tilt_deg(const glm::vec3& n) {
    return glm::degrees(std::acos(std::clamp(double(n.y), -1.0, 1.0)));
}

struct Move {
    int32_t surface = -1;  // -1: lost
    uint32_t vertex = 0;
};

}  // namespace

double apply_stability(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                       double spacing, double scene_scale, const Context* ctx) {
    if (!s.stability) {
        for (auto& c : surfaces) c.thickness = c.deposit;
        return 0.0;
    }
    const double stable_deg = s.repose_deg - 5.0;
    auto retained = [&](double tilt) {
        if (tilt <= stable_deg) return 1.0;
        if (tilt >= s.repose_deg) return s.dusting;
        double x = (tilt - stable_deg) / 5.0;
        return 1.0 + x * (s.dusting - 1.0);
    };
    std::vector<Adjacency> adj;
    for (const auto& c : surfaces) adj.push_back(adjacency(c));

    auto stable = [&](size_t si, uint32_t v) {
        return surfaces[si].area[v] > 0 && tilt_deg(surfaces[si].support[v]) <= stable_deg;
    };
    const int kMaxHops = 1 << 20, kMaxFalls = 32;
    const float lift = float(1e-5 * scene_scale);

    // Where the sliding snow of (si, v) comes to rest.
    auto trace = [&](size_t si, uint32_t v) {
        size_t cs = si;
        uint32_t cv = v;
        int falls = 0;
        for (int hop = 0; hop < kMaxHops; ++hop) {
            const CoveredSurface& c = surfaces[cs];
            if (!(cs == si && cv == v) && stable(cs, cv)) return Move{int32_t(cs), cv};
            // Steepest descent: the lowest neighbour below this vertex.
            const Adjacency& a = adj[cs];
            uint32_t best = cv;
            float best_y = c.positions[cv].y;
            for (uint32_t k = a.start[cv]; k < a.start[cv + 1]; ++k) {
                uint32_t u = a.list[k];
                if (c.positions[u].y < best_y) best = u, best_y = c.positions[u].y;
            }
            if (best != cv) { cv = best; continue; }
            // Nothing lower: fall over the edge, outward along the downhill side.
            if (++falls > kMaxFalls) return Move{};
            glm::vec3 n = c.normals[cv];
            glm::vec3 out(n.x, 0, n.z);
            float len = glm::length(out);
            out = len > 1e-6f ? out / len : glm::vec3(0);
            glm::vec3 origin = c.positions[cv] + out * float(0.5 * spacing) + glm::vec3(0, -lift, 0);
            core::RayHit h = scene.intersect(origin, glm::vec3(0, -1, 0), 0.0f, 1e30f);
            if (!h.hit || h.geometry >= surfaces.size()) return Move{};
            const CoveredSurface& t = surfaces[h.geometry];
            const uint32_t* tri = &t.indices[size_t(h.triangle) * 3];
            float w0 = 1 - h.u - h.v;
            cs = h.geometry;
            cv = (w0 >= h.u && w0 >= h.v) ? tri[0] : (h.u >= h.v ? tri[1] : tri[2]);
            if (stable(cs, cv)) return Move{int32_t(cs), cv};
        }
        return Move{};
    };

    double lost = 0;
    std::vector<std::vector<double>> received(surfaces.size());
    for (size_t si = 0; si < surfaces.size(); ++si) received[si].assign(surfaces[si].positions.size(), 0.0);
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        const size_t n = c.positions.size();
        std::vector<Move> moves(n);
        std::vector<double> moving(n, 0.0);  // kg
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
            if (ctx) ctx->check_cancel();
            for (size_t v = r.begin(); v != r.end(); ++v) {
                double keep = retained(tilt_deg(c.support[v]));
                c.thickness[v] = c.deposit[v] * keep;
                moving[v] = (c.deposit[v] - c.thickness[v]) * c.area[v] * s.density;
                if (moving[v] > 0) moves[v] = trace(si, uint32_t(v));
            }
        });
        for (size_t v = 0; v < n; ++v) {  // in source order: deterministic sums
            if (!(moving[v] > 0)) continue;
            if (moves[v].surface < 0) lost += moving[v];
            else received[moves[v].surface][moves[v].vertex] += moving[v];
        }
        if (ctx) ctx->progress("cover: stability", double(si + 1) / double(surfaces.size()));
    }
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        for (size_t v = 0; v < c.positions.size(); ++v)
            if (received[si][v] > 0) c.thickness[v] += received[si][v] / (s.density * c.area[v]);
    }
    return lost;
}

}  // namespace snowfx::plugin::cover
