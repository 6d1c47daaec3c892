#include "accumulation/repose.h"
#include "snowfx/common/constants.h"

#include "accumulation/random.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace snowfx::plugin::accumulation {
namespace {

constexpr int kDirs = 8;
constexpr int64_t kNoGate = std::numeric_limits<int64_t>::min();

// The 8 neighbours: offset, length in cells, and for a diagonal the two
// nodes it runs between (its gate).
struct Dir { int di, dj; double len; int g1i, g1j, g2i, g2j; bool gated; };
constexpr Dir kStencil[kDirs] = {
    {1, 0, 1, 0, 0, 0, 0, false}, {-1, 0, 1, 0, 0, 0, 0, false},
    {0, 1, 1, 0, 0, 0, 0, false}, {0, -1, 1, 0, 0, 0, 0, false},
    {1, 1, M_SQRT2, 1, 0, 0, 1, true}, {-1, 1, M_SQRT2, -1, 0, 0, 1, true},
    {1, -1, M_SQRT2, 1, 0, 0, -1, true}, {-1, -1, M_SQRT2, -1, 0, 0, -1, true},
};

// Ground in quanta (truncated: any fixed rounding will do, it is applied once per read).
inline int64_t ground_quanta(float g) { return int64_t(double(g) * (1.0 / Heightfield::kQuantum)); }

// One node's neighbourhood, read once: what limits it and where its excess can go.
struct Neighbour {
    size_t k;       // node index; SIZE_MAX beyond an open border (a sink)
    int64_t h;      // surface, quanta
    int64_t floor;  // max(own ground, gate): the drop counts from max(h, floor)
    int64_t gate;   // lower ground of the two nodes the move runs between (kNoGate: none)
    int64_t rise;   // tan(angle) |xy| in quanta
    double len;
};

}  // namespace

// The field's grid as the solver reads it (integer heights, 8 neighbours).
struct ReposeStencil {
    const Heightfield& f;
    bool open;
    int64_t rise[kDirs];
    const float* g;
    const int64_t* s;

    ReposeStencil(const Heightfield& field, const ReposeSettings& settings)
        : f(field), open(settings.open_border), g(field.ground().data()), s(field.snow().data()) {
        const double t = std::tan(settings.angle_deg * common::kPi / 180.0);
        // rise[d] >= 1: a move always descends, so rolling snow stops.
        for (int d = 0; d < kDirs; ++d)
            rise[d] = std::max<int64_t>(1, int64_t(t * kStencil[d].len * f.dx() / Heightfield::kQuantum));
    }
    int64_t ground(int i, int j) const {
        return ground_quanta(g[f.index(std::clamp(i, 0, f.nx() - 1), std::clamp(j, 0, f.nz() - 1))]);
    }
    int64_t height(size_t k) const { return ground_quanta(g[k]) + s[k]; }

    // Fills n[] with the neighbours of (i, j); returns how many. The 3 x 3
    // grounds around the node are read once: the neighbours' heights and the
    // diagonals' gates all come from them (clamped to the grid, as ground()).
    int gather(int i, int j, Neighbour* n) const {
        const int nx = f.nx(), nz = f.nz();
        const bool interior = i > 0 && j > 0 && i < nx - 1 && j < nz - 1;
        int64_t gq[3][3];  // gq[1 + di][1 + dj]
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di)
                gq[1 + di][1 + dj] = interior ? ground_quanta(g[f.index(i + di, j + dj)]) : ground(i + di, j + dj);
        const int64_t own = gq[1][1];
        int c = 0;
        for (int d = 0; d < kDirs; ++d) {
            const Dir& D = kStencil[d];
            const int a = i + D.di, b = j + D.dj;
            const bool inside = interior || (a >= 0 && b >= 0 && a < nx && b < nz);
            if (!inside && !open) continue;
            Neighbour& x = n[c++];
            if (inside) {
                x.k = f.index(a, b);
                x.h = gq[1 + D.di][1 + D.dj] + s[x.k];
            } else {  // beyond an open border: the border's ground, no snow
                x.k = SIZE_MAX;
                x.h = gq[1 + D.di][1 + D.dj];
            }
            x.gate = D.gated ? std::min(gq[1 + D.g1i][1 + D.g1j], gq[1 + D.g2i][1 + D.g2j]) : kNoGate;
            x.floor = std::max(own, x.gate);
            x.rise = rise[d];
            x.len = D.len;
        }
        return c;
    }
    static int64_t limit(const Neighbour* n, int c) {
        int64_t m = std::numeric_limits<int64_t>::max();
        for (int q = 0; q < c; ++q) m = std::min(m, std::max(n[q].h, n[q].floor) + n[q].rise);
        return m;
    }
};

void ReposeSolver::resize(const Heightfield& f) {
    if (pending_.size() == f.size()) return;
    pending_.assign(f.size(), 0);
    state_.assign(f.size(), 0);
    level_.assign(f.size(), std::numeric_limits<int64_t>::max());
}

void ReposeSolver::queue(const Heightfield& f, size_t k, int64_t quanta) {
    resize(f);
    __atomic_fetch_add(&pending_[k], quanta, __ATOMIC_RELAXED);
}

int64_t* ReposeSolver::queue_data(const Heightfield& f) {
    resize(f);
    return pending_.data();
}

void ReposeSolver::swap_queue(const Heightfield& f, std::vector<int64_t>& other) {
    resize(f);
    if (other.size() != pending_.size()) throw std::logic_error("repose: a queue of another size");
    pending_.swap(other);
}

// One grain of `g` quanta lands on node k and rolls: each node it reaches
// keeps what fits under its limit, and the rest rolls on to a lower
// neighbour it can reach, chosen at random in proportion to the drop per
// metre (the one binding the limit is always among them). Returns what
// rolled over an open border.
int64_t ReposeSolver::roll(const ReposeStencil& st, Heightfield& f, size_t k, int64_t g, StreamRng& rng) {
    int64_t* snow = f.snow().data();
    Neighbour n[kDirs];
    for (;;) {
        ++visited_;
        const int i = int(k % size_t(f.nx())), j = int(k / size_t(f.nx()));
        const int c = st.gather(i, j, n);
        const int64_t h0 = st.height(k);
        const int64_t keep = std::clamp(ReposeStencil::limit(n, c) - h0, int64_t(0), g);
        if (keep) {
            snow[k] += keep;
            f.refresh_top_at(k);  // roll() reads ground and snow only, so this can be done at once
            g -= keep;
            if (g == 0) return 0;
        }
        // The rest moves below where this node stood: the neighbour that binds
        // its limit is lower by rise - keep > 0 (a grain is at most the
        // smallest rise), so the path only descends and soon ends.
        const int64_t h = h0 + keep;
        double w[kDirs], total = 0;
        for (int q = 0; q < c; ++q) {
            w[q] = n[q].h < h0 && n[q].gate < h0 ? double(h - n[q].h) / n[q].len : 0.0;
            total += w[q];
        }
        double u = rng.uniform() * total;
        int pick = -1;
        for (int q = 0; q < c; ++q)
            if (w[q] > 0) {
                pick = q;
                if ((u -= w[q]) < 0) break;
            }
        if (n[pick].k == SIZE_MAX) return g;  // over an open border
        k = n[pick].k;
    }
}

int64_t ReposeSolver::place(Heightfield& f, const ReposeSettings& settings) {
    resize(f);
    const ReposeStencil st(f, settings);
    // Lowest node first: snow that lands low has settled when snow from
    // higher up rolls onto it, so each node fills to its limit in one pass.
    // The queued nodes are gathered in parallel; (height, node) is a strict
    // order, so the sorted list is the same whatever the thread count.
    using Order = std::vector<std::pair<int64_t, uint32_t>>;
    Order order = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, pending_.size(), size_t(1) << 14), Order{},
        [&](const tbb::blocked_range<size_t>& r, Order acc) {
            for (size_t k = r.begin(); k != r.end(); ++k)
                if (pending_[k] != 0) acc.push_back({st.height(k), uint32_t(k)});
            return acc;
        },
        [](Order a, const Order& b) {
            a.insert(a.end(), b.begin(), b.end());
            return a;
        });
    tbb::parallel_sort(order.begin(), order.end());
    StreamRng rng(seed_ ^ 0x524F4C4Cull, 0, epoch_++);
    // Grains of about a node's capacity, one at a time (so a large load
    // builds a cone, not a sheet pushed outwards).
    const int64_t grain = st.rise[0];
    int64_t outflow = 0;
    visited_ = 0;
    for (const auto& [h, k] : order) {
        for (int64_t p = pending_[k]; p > 0; p -= grain) outflow += roll(st, f, k, std::min(p, grain), rng);
        pending_[k] = 0;
    }
    return outflow;
}

int64_t ReposeSolver::stabilise(Heightfield& f, const ReposeSettings& settings) {
    resize(f);
    const ReposeStencil st(f, settings);
    const int nx = f.nx(), nz = f.nz();
    // The over-steep nodes and their limits, row by row (in index order).
    struct Seed { int64_t v; uint32_t k; };
    using Seeds = std::vector<Seed>;
    Seeds seeds = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, nz, 16), Seeds{},
        [&](const tbb::blocked_range<int>& r, Seeds acc) {
            Neighbour n[kDirs];
            for (int j = r.begin(); j != r.end(); ++j)
                for (int i = 0; i < nx; ++i) {
                    const size_t k = f.index(i, j);
                    if (f.snow()[k] <= 0) continue;
                    const int64_t lim = ReposeStencil::limit(n, st.gather(i, j, n));
                    if (st.height(k) > lim) acc.push_back({lim, uint32_t(k)});
                }
            return acc;
        },
        [](Seeds a, const Seeds& b) {
            a.insert(a.end(), b.begin(), b.end());
            return a;
        });
    if (seeds.empty()) return 0;

    // Priority flood from the lowest stable height up: the largest stable
    // surface below the current one. A node's stable height is the least of
    // its own and max(neighbour's, floor) + rise over its neighbours; each
    // is increasing in the neighbour's, so lowest-first settles every node once.
    auto greater = [](const Seed& a, const Seed& b) { return a.v != b.v ? a.v > b.v : a.k > b.k; };
    for (const Seed& s : seeds) {
        level_[s.k] = s.v;
        touched_.push_back(s.k);
    }
    std::make_heap(seeds.begin(), seeds.end(), greater);
    std::vector<size_t> lowered;
    while (!seeds.empty()) {
        std::pop_heap(seeds.begin(), seeds.end(), greater);
        const Seed s = seeds.back();
        seeds.pop_back();
        if (state_[s.k] == 2 || s.v != level_[s.k]) continue;  // settled, or a stale entry
        state_[s.k] = 2;
        lowered.push_back(s.k);
        const int i = int(s.k % size_t(nx)), j = int(s.k / size_t(nx));
        for (int d = 0; d < kDirs; ++d) {  // the neighbours whose limit this node sets
            const Dir& D = kStencil[d];
            const int a = i + D.di, b = j + D.dj;
            if (a < 0 || b < 0 || a >= nx || b >= nz) continue;
            const size_t y = f.index(a, b);
            if (state_[y] == 2) continue;
            // Seen from y the move is the reverse one, between the same two nodes.
            const int64_t gate = D.gated ? std::min(st.ground(i + D.g1i, j + D.g1j), st.ground(i + D.g2i, j + D.g2j))
                                         : kNoGate;
            const int64_t v = std::max(s.v, std::max(ground_quanta(f.ground()[y]), gate)) + st.rise[d];
            const int64_t now = level_[y] != std::numeric_limits<int64_t>::max() ? level_[y] : st.height(y);
            if (v >= now) continue;
            if (level_[y] == std::numeric_limits<int64_t>::max()) touched_.push_back(y);
            level_[y] = v;
            seeds.push_back({v, uint32_t(y)});
            std::push_heap(seeds.begin(), seeds.end(), greater);
        }
    }
    // What the flood cut off is placed downhill of where it was.
    int64_t* snow = f.snow().data();
    for (size_t k : lowered) {
        const int64_t cut = st.height(k) - level_[k];
        snow[k] -= cut;
        pending_[k] += cut;
    }
    for (size_t k : touched_) {
        level_[k] = std::numeric_limits<int64_t>::max();
        state_[k] = 0;
        f.refresh_top_at(k);
    }
    touched_.clear();
    return place(f, settings);
}

double snow_slope(const Heightfield& f, int i, int j) {
    const size_t k = f.index(i, j);
    if (f.snow()[k] <= 0) return 0.0;
    const double h = f.surface(k), g = f.ground()[k];
    double m = 0;
    for (const Dir& D : kStencil) {
        const int a = i + D.di, b = j + D.dj;
        if (a < 0 || b < 0 || a >= f.nx() || b >= f.nz()) continue;
        const double gate = D.gated ? std::min(f.ground()[f.index(i + D.g1i, j + D.g1j)],
                                               f.ground()[f.index(i + D.g2i, j + D.g2j)])
                                    : -1e300;
        m = std::max(m, (h - std::max({f.surface(f.index(a, b)), g, gate})) / (D.len * f.dx()));
    }
    return m;
}

double max_snow_slope(const Heightfield& f) {
    return tbb::parallel_reduce(
        tbb::blocked_range<int>(0, f.nz(), 16), 0.0,
        [&](const tbb::blocked_range<int>& r, double m) {
            for (int j = r.begin(); j != r.end(); ++j)
                for (int i = 0; i < f.nx(); ++i) m = std::max(m, snow_slope(f, i, j));
            return m;
        },
        [](double a, double b) { return std::max(a, b); });
}

}  // namespace snowfx::plugin::accumulation
