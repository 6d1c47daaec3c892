// The settler of loose snow (angle-of-repose stability, step 2): one class,
// defined in three files by what it does. settle.cpp describes the model and
// holds the set-up, the loop and the mass moves; settle_fall.cpp the falling
// and routing (snow leaving a vertex downhill or over an edge, and where it
// lands); settle_pile.cpp the piling (bringing resting vertices to the stable
// state). Private to those three files.
#pragma once

#include "cover/clearance.h"
#include "cover/cluster_graph.h"
#include "cover/coverage.h"
#include "cover/fall_landing.h"
#include "cover/snow_route.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace snowfx::plugin::cover::settling {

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
            const CoverSettings& s, double spacing, double scene_scale, const Context* ctx);

    Settled run(const std::vector<std::vector<double>>& loose_kg);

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
    // Snow on a patch under a blocked sky that does not rest there (shedding
    // or free) moves on however little it is: the rule lets none stay there.
    bool must_move(uint32_t i) const { return dark_[i] && !rests(i) && kind_[i] != kBlocked && loose_[i] > 0; }

    // Height of free space above a point: to the first surface above, or the
    // point itself when that surface is seen from behind (inside a solid).
    double clearance(const glm::vec3& q) const;

    // Moves m (kg) of loose snow from a to b, with its share of foreign snow;
    // all of it is foreign once it has changed targets. On a patch under a
    // blocked sky it counts as having come by `route` (snow_route.h).
    void move(uint32_t a, uint32_t b, double m, SnowRoute route);
    void leave(uint32_t a, double m);
    // m (kg) leaves a patch under a blocked sky: each route keeps its share of the rest.
    void take_routes(uint32_t a, double m);
    // The snow just laid on patch i's members (thickness now minus `before`), by i's routes.
    void record_routes(CoveredSurface& c, uint32_t i, const std::vector<uint32_t>& members, const std::vector<double>& before);

    // Vertex i changed: it and its resting neighbours with loose snow may be unstable.
    void touched(uint32_t i);
    void queue(uint32_t i);
    // A shedding patch may be buried (a pocket filled by the snow around it)
    // if it faces free space; under a blocked sky only if it is open straight
    // up (issue 25): a pyramid's foot line in the ground reads exposure 0 (its
    // occlusion rays graze the junction) yet is open above, and the snow
    // sliding to it piles there; a pocket under the dragon's coils is not
    // (any member of the patch blocked straight up),
    // and snow there falls on instead of taking spread snow like a floor.
    bool can_bury(uint32_t u) const {
        return kind_[u] == kShedding && cap_[u] > p_[u].y && (!dark_[u] || up_open_[u]);
    }
    void bury(uint32_t u);

    // --- falling ------------------------------------------------------------------
    // Horizontal direction snow leaves vertex u by: its normal's, or outward
    // across a free mesh boundary, or none (straight below a tip). A free
    // node's snow came over its rim off the faces above it, and leaves along
    // their downhill direction too (free_out_).
    glm::dvec2 outward(uint32_t u) const;
    // Is there anything straight above point q (the fall then starts under
    // the host: the snow got there along its underside, not from the sky)?
    bool under_cover(const glm::vec3& q) const { return covered_above(scene_, q); }

    // Where snow falling from u lands (a fine vertex, global id), or kLeft.
    // `dynamic`: also refuse full vertices and, on u's own target, snow tops
    // standing above the start (the state of the piles at this moment).
    // A face the fall meets from above whose vertices all refuse the snow
    // (not lower than u, a wall, full) is not passed through: the host is
    // solid, so the snow goes on downhill along that face (or along `out`
    // on a level one), a spacing further, and falls again from there (issue
    // 25: rays through the dragon's body put 0.0254 kg on the ground and the
    // lower coils under it, where the sky is blocked straight up).
    int64_t landing(uint32_t u, glm::dvec2 out, bool dynamic) const;
    int64_t landing_from(uint32_t u, const glm::vec3& origin, glm::dvec2 out, bool dynamic) const;

    // Where a fall from point q leaves along `out` starts. Beyond an edge, just
    // above it: a base edge resting on the ground lands on it. Straight below
    // a tip (no outward direction), just below.
    glm::vec3 fall_origin(const glm::vec3& q, glm::dvec2 out) const;
    // Where snow that reaches free node i falls from, and where it lands: from
    // where it came over the node's rim (its spill member, cluster_graph.h); if
    // that fall leaves the scene, from the first of its representative and its
    // other members whose fall lands. The node is a patch about the depth
    // across, so where in it the snow goes over is known to that size only; a
    // patch under an eave can reach over the post that holds the eave up, and
    // a ray from there meets the post, not the ground around it (issue 25: 0.16
    // kg left the scene of CoverFall.MassBalanceAcrossTargetsAndTheGround).
    void free_fall(uint32_t i);

    // Falls of every vertex that snow leaves by falling (free ones), at once.
    void precompute_falls();

    // Snow leaving vertex u by falling (outward along `out`).
    void fall(uint32_t u, glm::dvec2 out, double m, bool cached);

    // Snow leaving u slid in under a shelter: u is under a blocked sky and
    // carries snow (a free node's snow came over its rim from a neighbour
    // that faces up, and falls from there: from directly above what it
    // lands on).
    bool slid_in(uint32_t u) const { return dark_[u] && kind_[u] != kFree; }

    // A fall from u comes to rest on node n at fine vertex f (global id):
    // on a sheltered node where it landed (fall_landing.h).
    void land(uint32_t u, uint32_t n, uint32_t f, double m, SnowRoute route);

    // Snow a full resting node cannot hold (it stands up to the overhang
    // above it, and nothing lower beside it has room: a crevice full to the
    // brim). It does not fall through the node's own support (a ray from
    // under an upward face runs through the host, and the snow landed under
    // it, under a blocked sky: issue 25, 0.011 kg on the dragon): the
    // holding neighbours whose tops are lower take what fits under their
    // clearance and their top, in order; what none takes has no place on the
    // targets (it stays against the overhang, above the brim) and leaves.
    void overflow(uint32_t u, double m);

    // Snow falling from u (from `origin`, along `out`) reaches fine vertex f
    // (global id; kLeft: nothing). A sheltered vertex does not keep a fall
    // from a vertex that is itself under a blocked sky, nor one that starts
    // with the host straight above it (that snow slid in under the shelter,
    // it did not fall from the sky): it passes on a
    // spacing beyond f along the fall (or f's own outward direction) and falls
    // again from there, until it lands where it may rest or leaves the scene.
    // Where none turns up in kPassOn steps it has no place on the targets
    // and leaves the scene (counted: unplaced_), as a full patch's excess
    // does (overflow); resting where it last landed broke the rule (issue 25:
    // 0.0057 kg under the dragon). On a patch under a blocked sky a landing
    // counts as a fall from open sky only when it did not slide in first.
    void deliver(uint32_t u, int64_t f, double m, const glm::vec3& origin, glm::dvec2 out);

    // --- 1. routing ----------------------------------------------------------------
    void route(uint32_t u);

    // --- 2. piling -----------------------------------------------------------------
    size_t pile();

    // Brings resting vertex v to the stable state (see the top of the file).
    void settle(uint32_t v);

    // The edge condition: top(v) <= level(w) + tan(repose) * distance.
    void relax_edge(uint32_t v, uint32_t w, double d);

    // Limits the snow-top gradient of triangle t to tan(repose): the tops are
    // scaled toward their mass-weighted mean (mass conserving; only loose snow
    // moves; no top rises above its clearance).
    void relax_triangle(uint32_t t);

    std::vector<CoveredSurface>& surfaces_;
    const core::RayScene& scene_;
    const Context* ctx_;
    const ClusterGraph& g_;
    const double slope_, density_, spacing_, lift_;
    std::vector<glm::vec3> p_, spill_, from_, normal_;  // from_: where a free node's snow falls from
    std::vector<glm::dvec2> free_out_;                  // a free node's fall direction (outward)
    std::vector<uint8_t> kind_, dark_, queued_, in_heap_;  // dark_: the whole fall cone blocked
    std::vector<uint8_t> up_open_;  // a shedding patch under a blocked sky whose every member is open straight up
    std::vector<double> k_, hfix_, cap_, loose_, foreign_;
    std::vector<int64_t> land_;
    // Per patch under a blocked sky (dark_), its loose snow (kg) by the route it came by.
    std::vector<std::array<double, kSnowRoutes>> route_kg_;
    std::priority_queue<std::pair<float, uint32_t>> heap_;  // highest first; ties: larger index first
    std::deque<uint32_t> fifo_;
    std::vector<std::pair<uint32_t, double>> parts_;
    std::vector<std::pair<uint32_t, Landing>> landings_;  // (sheltered node, where a fall rested on it)
    double left_ = 0, min_move_ = 0, unplaced_ = 0;
    size_t buried_ = 0, steps_ = 0, falls_ = 0;
};

}  // namespace snowfx::plugin::cover::settling
