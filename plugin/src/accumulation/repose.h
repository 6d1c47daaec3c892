// Exact angle-of-repose stabilisation of the snow on a heightfield.
//
// The rule: where there is snow, the surface never descends to one of its 8
// neighbours more steeply than tan(repose angle); the slope is this steepest
// descent (snow_slope(), what the tests measure). The drop from node x to a
// neighbour y counts only x's own snow:
//     drop(x, y) = h(x) - max(h(y), g(x), gate(x, y))   (h surface, g ground)
// so the side of a raised object or a bare cliff is not a snow slope, and the
// snow on a rim may stand at most tan(angle) |xy| above the rim before it
// spills over it. gate(x, y) is the lower ground of the two nodes a diagonal
// runs between (none for the 4 axis neighbours): a diagonal pinched between
// two higher grounds is a pass over that ground, so snow neither slides nor
// leans through a wall one node thick that runs diagonally.
//
// Heights are integer snow quanta (ground rounded once), so every test is
// exact and every transfer conserves mass exactly. Two operations keep the rule:
//  - place(): new snow queued on nodes (this step's deposits) is settled in
//    grains of about one node's capacity (tan(angle) dx), lowest node first:
//    a grain keeps what fits under the node's limit and rolls the rest to a
//    lower neighbour (at random, in proportion to the drop), which does the
//    same. Raising a node only loosens its neighbours' limits, so the surface
//    is stable after every grain: one pass, exact. Grain by grain, a load
//    builds a cone from its foot up (as grains on a real pile do) instead of
//    being pushed out as a sheet.
//  - stabilise(): any surface. The largest stable surface below it (the
//    minimal height reduction; a priority flood from the lowest node up,
//    Dijkstra-like, exact), then the removed snow placed downhill by place().
// Both settle serially in (height, node index) order, with a seeded random
// stream (only the scan for queued nodes and its sort run in parallel, and a
// strict order sorts the same on any thread count): the result does not
// depend on the thread count. The work grows as
// 1 / tan(angle)^2 (wider piles, smaller grains), so angles start at 10 degrees.
//
// Border: closed (the grid edge is a mirror: snow neither leaves nor leans on
// it) or open (beyond the edge the ground continues at the border's height
// with no snow; snow that slides over the edge leaves the grid and is counted).
#pragma once

#include "accumulation/heightfield.h"
#include "accumulation/random.h"

#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

struct ReposeSettings {
    double angle_deg = 50.0;  // repose angle, degrees from horizontal, [10, 90)
    bool open_border = false;
};

struct ReposeStencil;

class ReposeSolver {
public:
    // `seed` drives the random choice of the way a grain rolls (deterministic).
    explicit ReposeSolver(uint64_t seed = 0) : seed_(seed) {}
    // Adds `quanta` of new snow on node k, to be settled by place().
    // Thread-safe (integer atomic adds commute). Sizes itself on first use.
    void queue(const Heightfield& field, size_t k, int64_t quanta);
    // The queue as a raw array (one entry per node), for bulk deposits.
    int64_t* queue_data(const Heightfield& field);
    // Exchanges the queue with `other` (one entry per node): new snow can be
    // gathered in one while place() settles the other.
    void swap_queue(const Heightfield& field, std::vector<int64_t>& other);
    // Settles the queued snow on a stable surface; refreshes top() where the
    // snow changed. Returns the quanta that left the grid (open border).
    int64_t place(Heightfield& field, const ReposeSettings& settings);
    // Makes any surface stable. Returns the quanta that left the grid.
    int64_t stabilise(Heightfield& field, const ReposeSettings& settings);
    // Nodes visited by rolling snow in the last place() (diagnostics, benchmarks).
    size_t visited() const { return visited_; }

private:
    void resize(const Heightfield& field);
    int64_t roll(const ReposeStencil& st, Heightfield& f, size_t k, int64_t g, StreamRng& rng);
    uint64_t seed_;
    uint64_t epoch_ = 0;            // place() calls so far (a fresh random stream each)
    std::vector<int64_t> pending_;  // queued snow per node
    std::vector<uint8_t> state_;    // 2: lowered by the flood
    std::vector<int64_t> level_;    // flood: tentative stable height (quanta)
    std::vector<size_t> touched_;
    size_t visited_ = 0;
};

// The repose rule's slope at a node, as the tests measure it: the steepest
// descent of its snow to its 8 neighbours, max_y drop(x, y) / |xy| (tangent;
// 0 without snow), neighbours inside the grid.
double snow_slope(const Heightfield& field, int i, int j);
double max_snow_slope(const Heightfield& field);

}  // namespace snowfx::plugin::accumulation
