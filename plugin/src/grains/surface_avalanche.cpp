// The avalanche projection (surface_avalanche.h).
#include "grains/surface_avalanche.h"

#include "grains/sphere_volume.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace snowfx::plugin::grains {
namespace {

constexpr float kNone = -std::numeric_limits<float>::infinity();
// The eight neighbours, axis ones first (ties go to them).
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDz[8] = {0, 0, 1, -1, 1, -1, 1, -1};
// The eight directions as unit vectors across up.
const glm::vec2 kGrid[8] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {0.70710678f, 0.70710678f}, {0.70710678f, -0.70710678f},
                            {-0.70710678f, 0.70710678f}, {-0.70710678f, -0.70710678f}};
// Steps of a distance-field march down to the host.
constexpr int kMarch = 64;
// Bulk packing fraction of a settled pile of spheres (random packing,
// between loose 0.55 and close 0.64; the solver's packed piles hold about 0.6).
constexpr float kPacking = 0.6f;

uint64_t mix(uint64_t h) {
    h += 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return h ^ (h >> 31);
}

struct Column {
    int ix = 0, iz = 0;
    std::vector<uint32_t> rest;  // resting grains, by top height (ascending)
    std::vector<uint32_t> all;   // every grain whose centre lies in the column
    float floor = kNone;         // the host's surface under the centre (kNone: none found)
    bool floor_done = false;
    float volume = 0;            // m³: the resting grains' volume above the floor
    float surface = 0;           // Height::surface: the cached height
    bool surface_done = false;
};

class HeightMap {
public:
    HeightMap(std::vector<glm::vec3>& x, const std::vector<float>& r, const std::vector<glm::vec3>& v,
              const HostSdf* host, const glm::vec3& up, const AvalancheSettings& s)
        : x_(x), r_(r), host_(host), up_(up), s_(s) {
        // A frame across up (e1, e2).
        const glm::vec3 a = std::abs(up.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
        e1_ = glm::normalize(glm::cross(up, a));
        e2_ = glm::cross(e1_, up);
        for (size_t i = 0; i < x.size(); ++i) {
            r_max_ = std::max(r_max_, r[i]);
            const int c = column_at(x[i]);
            cols_[size_t(c)].all.push_back(uint32_t(i));
            if (glm::length(v[i]) < s.rest_speed) cols_[size_t(c)].rest.push_back(uint32_t(i));
        }
        const size_t n = cols_.size();
        for (size_t c = 0; c < n; ++c) {
            auto& rest = cols_[c].rest;
            std::sort(rest.begin(), rest.end(), [&](uint32_t i, uint32_t j) {
                const float hi = top(i), hj = top(j);
                return hi < hj || (hi == hj && i < j);
            });
            if (rest.empty()) continue;
            add_neighbours(int(c));
            // The floor under an occupied column: the host below its top
            // grain (grains under an overhang of the host are not this
            // surface's), or with no host the lowest grain's bottom.
            Column& col = cols_[c];
            col.floor_done = true;
            const uint32_t t = col.rest.back();
            col.floor = march_down(x[t], 0.0f);
            if (col.floor == kNone) col.floor = glm::dot(x[col.rest.front()], up) - r[col.rest.front()];
            for (uint32_t i : col.rest)
                if (glm::dot(x[i], up) >= col.floor) col.volume += grain_volume(i);
        }
    }

    size_t size() const { return cols_.size(); }
    Column& col(int c) { return cols_[size_t(c)]; }
    float top(uint32_t i) const { return glm::dot(x_[i], up_) + r_[i]; }

    int find(int ix, int iz) const {
        auto it = index_.find(key(ix, iz));
        return it == index_.end() ? -1 : it->second;
    }
    int neighbour(int c, int k) const { return find(cols_[size_t(c)].ix + kDx[k], cols_[size_t(c)].iz + kDz[k]); }
    float distance_to(int k) const { return s_.cell * (k < 4 ? 1.0f : std::sqrt(2.0f)); }

    float grain_volume(uint32_t i) const { return sphere_volume(r_[i]); }
    // The height a grain adds to a column (its volume spread over the
    // column at the bulk packing).
    float layer(uint32_t i) const { return grain_volume(i) / (kPacking * s_.cell * s_.cell); }

    // The column's surface height: the floor plus its resting grains'
    // volume spread over the column at the bulk packing (the sandpile's
    // height is its mass: continuous in steps of a grain's share, where the
    // top grain's height comes in layers of a diameter); an empty column's
    // is the host under its centre (kNone: none found).
    float height(int c) {
        Column& col = cols_[size_t(c)];
        if (!col.floor_done) {
            // Found once; an empty column none of whose neighbours holds a
            // grain yet has no start to march from: looked for again later
            // (the pile's foot grows into it).
            float start = kNone;
            for (int k = 0; k < 8; ++k) {
                const int n = neighbour(c, k);
                if (n >= 0 && !cols_[size_t(n)].rest.empty()) start = std::max(start, top(cols_[size_t(n)].rest.back()));
            }
            if (start > kNone) {
                col.floor = march_down(centre(col) + up_ * (start + s_.cell), 0.0f);
                col.floor_done = true;
            }
        }
        if (col.floor == kNone) return kNone;
        if (s_.height == AvalancheSettings::Height::mass) return col.floor + col.volume / (kPacking * s_.cell * s_.cell);
        if (!col.surface_done) col.surface = surface_height(col), col.surface_done = true;
        return col.surface;
    }

    // Height::surface: the top of a grain of the largest radius dropped
    // onto the column, averaged over nine spots across it (the same spots
    // a moved grain is dropped at): touching the highest resting grain
    // under the spot, or on the column's floor.
    float surface_height(const Column& col) const {
        const float rp = r_max_;
        double sum = 0;
        for (int p = 0; p < 9; ++p) {
            const glm::vec3 at = centre(col) + e1_ * (float(p % 3 - 1) * s_.cell / 3) +
                                 e2_ * (float(p / 3 - 1) * s_.cell / 3);
            float y = col.floor + rp;
            for_each_around(col, &Column::rest, [&](uint32_t j) {
                const glm::vec3 d = x_[j] - at;
                const float a = glm::dot(d, e1_), b = glm::dot(d, e2_), q2 = a * a + b * b, rr = rp + r_[j];
                if (q2 < rr * rr) y = std::max(y, glm::dot(x_[j], up_) + std::sqrt(rr * rr - q2));
            });
            sum += double(y + rp);
        }
        return float(sum / 9);
    }

    // A move changed the grains of column c: the surface heights that see
    // them (its own and its eight neighbours') are found again.
    void surface_changed(int c) {
        cols_[size_t(c)].surface_done = false;
        for (int k = 0; k < 8; ++k) {
            const int n = neighbour(c, k);
            if (n >= 0) cols_[size_t(n)].surface_done = false;
        }
    }

    // Visits the columns within reach of column c: up to `baseline` away
    // along each of the eight directions, a direction ending at the first
    // missing column or one without a height (no floor found). Calls
    // visit(height, distance) for each; a false return ends the walk.
    template <class Visit>
    void walk_reach(int c, Visit&& visit) {
        const int K = std::max(1, s_.baseline);
        for (int k = 0; k < 8; ++k)
            for (int j = 1; j <= K; ++j) {
                const int n = find(cols_[size_t(c)].ix + j * kDx[k], cols_[size_t(c)].iz + j * kDz[k]);
                if (n < 0) break;
                const float hn = height(n);
                if (hn == kNone) break;
                if (!visit(hn, float(j) * distance_to(k))) return;
            }
    }

    // Whether column c is over-steep: its step to some column j columns
    // away (up to `baseline`, along one of the eight directions) exceeds
    // tan θr j d + rounding. A grain's move lowers the difference by 2 u
    // (u: the height one grain adds): made when the difference exceeds
    // tan θr d + u, so the slopes end within u / d of tan θr either side,
    // rounded to the nearest grain (not always below it, which would leave
    // them lower by u / d on average); a slope over j columns resolves
    // steps of u / (j d), where the next column alone rounds it to whole
    // grains. `slope`: the steepest slope (tan) against any of them.
    bool over_steep(int c, float& slope, float rounding) {
        const float h = height(c);
        bool steep = false;
        slope = 0;
        walk_reach(c, [&](float hn, float d) {
            slope = std::max(slope, (h - hn) / d);
            if ((h - hn - rounding) / d > s_.tan_angle) steep = true;
            return true;
        });
        return steep;
    }

    // Whether column n, given one grain more (its height up by u), would
    // still not be over-steep: its step to every column within reach is at
    // most tan θr times their distance (the stop rule, h + u - h_m - u <=
    // tan θr d, so the grain does not start a new avalanche where it lands).
    bool takes(int n) {
        const float h = height(n);
        if (h == kNone) return false;
        bool ok = true;
        walk_reach(n, [&](float hm, float d) { return ok = !((h - hm) / d > s_.tan_angle); });
        return ok;
    }

    // Where column c's top grain may go, in the order to try: the path of
    // steepest descent from c (each next column the neighbour the current
    // one falls to most steeply, while one is lower), and on it first the
    // columns that take the grain without becoming over-steep, nearest
    // first, then the path's end (its lowest column). The nearest such
    // column is where a rolling grain stops (the flank below an over-steep
    // column is built up from the foot at the angle, and no material is
    // carried past a place that holds it); an over-steep column is never
    // left because one destination refused the grain. Empty when no
    // neighbour of c is lower.
    std::vector<int> destinations(int c) {
        std::vector<int> path;
        int at = c;
        float h_at = height(c);
        // Bounded by the map's size (heights strictly fall along the path).
        for (size_t step = 0; step < cols_.size(); ++step) {
            int next = -1;
            float most = 0, h_next = 0;
            for (int k = 0; k < 8; ++k) {
                const int n = neighbour(at, k);
                if (n < 0) continue;
                const float hn = height(n);
                if (hn == kNone || !(hn < h_at)) continue;
                const float sl = (h_at - hn) / distance_to(k);
                if (sl > most) most = sl, next = n, h_next = hn;
            }
            if (next < 0) break;
            // Grow the map ahead of the descent (a pile's foot: empty columns).
            add_neighbours(next);
            at = next, h_at = h_next;
            path.push_back(at);
        }
        std::vector<int> out;
        for (int n : path)
            if (takes(n)) out.push_back(n);
        if (!path.empty() && (out.empty() || out.back() != path.back())) out.push_back(path.back());
        return out;
    }

    // Moves column c's top grain onto column n (see the header). False
    // when it would not come to rest lower (it stays).
    bool move_top(int c, int n, int pass) {
        Column &from = cols_[size_t(c)], &to = cols_[size_t(n)];
        const uint32_t g = from.rest.back();
        const float rg = r_[g];
        const float y_old = glm::dot(x_[g], up_);
        // Dropped where it lands lowest in the destination column (it rolls
        // into the column's lowest spot): of nine points across it, each
        // where the grain comes to touch the highest grain under it, or the
        // host. Jittered by up to a quarter radius, so that grains dropped
        // onto one spot do not balance on top of one another.
        const uint64_t h = mix(uint64_t(g) * 0x100000001b3ull + uint64_t(pass));
        const glm::vec3 jitter = e1_ * ((float(h & 0xffff) / 65535.0f - 0.5f) * 0.5f * rg) +
                                 e2_ * ((float((h >> 16) & 0xffff) / 65535.0f - 0.5f) * 0.5f * rg);
        float y = kNone;
        glm::vec3 across(0.0f);
        bool held = false;
        for (int p = 0; p < 9; ++p) {
            glm::vec3 at = centre(to) + jitter + e1_ * (float(p % 3 - 1) * s_.cell / 3) +
                           e2_ * (float(p / 3 - 1) * s_.cell / 3);
            float land = landing(at, g, to, y_old);
            if (land == kNone) continue;
            if (s_.pocket_reach <= 0) {
                if (y == kNone || land < y) y = land, across = at;
                continue;
            }
            // With the pocket search: from each spot the grain rolls into
            // the pocket under it; the lowest pocket that holds it (three
            // grains under it, or the host) is taken, else the lowest spot.
            // A roll stopped by the reach or the column's edge leaves the
            // grain on one or two grains, which the settle then slumps
            // (docs/grains-projection-deposit.md).
            roll_into_pocket(g, n, y_old, at, land);
            const bool in_pocket = holds(g, to, at + up_ * land);
            if (y == kNone || (in_pocket && !held) || (in_pocket == held && land < y)) y = land, across = at, held = in_pocket;
        }
        if (y == kNone) return false;
        if (y > y_old - 0.5f * rg) return false;
        x_[g] = across + up_ * y;
        moves_.push_back({g, x_[g], centre(to)});
        if (y_old >= from.floor) from.volume -= grain_volume(g);
        from.rest.pop_back();
        from.all.erase(std::find(from.all.begin(), from.all.end(), g));
        if (to.floor != kNone && y >= to.floor) to.volume += grain_volume(g);
        to.all.push_back(g);
        auto& rest = to.rest;
        const float hg = top(g);
        auto at = std::upper_bound(rest.begin(), rest.end(), g, [&](uint32_t a, uint32_t b) {
            const float ha = hg, hb = top(b);
            return ha < hb || (ha == hb && a < b);
        });
        rest.insert(at, g);
        add_neighbours(n);
        surface_changed(c), surface_changed(n);
        return true;
    }

    // Rolls a dropped grain from where it first touched (`across`, height
    // y) down into the pocket under it: a pattern search on the landing
    // height over spots across up within pocket_reach of the first touch,
    // steps from half the reach down to a hundredth of a radius. Directions:
    // the grid's eight, away from each grain it touches (rolling off one
    // sphere) and both ways along the groove of each pair it touches. A
    // minimum is a pocket of three grains or the host. The grain stays in
    // column n, the one the stop rule chose: a roll across into a neighbour
    // (on a slope, mostly the lower one) carries material past the column
    // that takes it, and the projected flank ends under the angle
    // (docs/grains-projection.md: 37 % of a column's moves crossed, and the
    // projection's own height map stood at 40.3-41.5° against 41.7-42.5°
    // without the search); the reach (about a radius) keeps it from running
    // to the column's downhill edge.
    void roll_into_pocket(uint32_t g, int n, float y_old, glm::vec3& across, float& y) {
        const Column& to = cols_[size_t(n)];
        const float rg = r_[g];
        const glm::vec3 start = across;
        std::vector<glm::vec2> dirs, touch;
        for (float step = 0.5f * s_.pocket_reach; step > 0.01f * rg;) {
            touch.clear();
            const glm::vec3 p = across + up_ * y;
            for_each_around(to, &Column::all, [&](uint32_t j) {
                if (j == g) return;
                const glm::vec3 d = x_[j] - p;
                const glm::vec2 q(glm::dot(d, e1_), glm::dot(d, e2_));
                const float h = glm::dot(d, up_), rr = rg + r_[j] + 0.02f * rg;
                if (q.x * q.x + q.y * q.y + h * h < rr * rr) touch.push_back(q);
            });
            dirs.assign(std::begin(kGrid), std::end(kGrid));
            for (size_t a = 0; a < touch.size(); ++a) {
                if (glm::length(touch[a]) > 0) dirs.push_back(-glm::normalize(touch[a]));
                for (size_t b = a + 1; b < touch.size(); ++b) {
                    const glm::vec2 u = touch[b] - touch[a];
                    if (!(glm::length(u) > 0)) continue;
                    const glm::vec2 w = glm::normalize(glm::vec2(-u.y, u.x));
                    dirs.push_back(w), dirs.push_back(-w);
                }
            }
            bool better = false;
            for (const glm::vec2& d : dirs) {
                const glm::vec3 off = across - start + e1_ * (d.x * step) + e2_ * (d.y * step);
                const float oa = glm::dot(off, e1_), ob = glm::dot(off, e2_);
                if (oa * oa + ob * ob > s_.pocket_reach * s_.pocket_reach) continue;
                const glm::vec3 at = across + e1_ * (d.x * step) + e2_ * (d.y * step);
                const int ix = int(std::floor(glm::dot(at, e1_) / s_.cell)), iz = int(std::floor(glm::dot(at, e2_) / s_.cell));
                if (ix != to.ix || iz != to.iz) continue;
                const float land = landing(at, g, to, y_old);
                if (land != kNone && land < y) {
                    y = land, across = at, better = true;
                    break;
                }
            }
            if (!better) step *= 0.5f;
        }
    }

    // Whether grain g at p is held where it is: it touches three grains
    // lower than it (a pocket) or the host. Touching: within a fiftieth of
    // a radius, plus the rounding of two stored positions (far from the
    // origin a coordinate is rounded to half an ulp: 0.49 mm at 1e4 m, a
    // twentieth of a 1 cm grain, more than the fiftieth).
    bool holds(uint32_t g, const Column& to, const glm::vec3& p) const {
        const float rg = r_[g];
        const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0f});
        const float tol = 0.02f * rg + 2 * (std::nextafter(m, 2 * m) - m);
        if (host_ && host_->distance(p) < 1.05f * rg + tol) return true;
        int below = 0;
        for_each_around(to, &Column::all, [&](uint32_t j) {
            if (j == g) return;
            const glm::vec3 d = x_[j] - p;
            const float a = glm::dot(d, e1_), b = glm::dot(d, e2_), h = glm::dot(d, up_), rr = rg + r_[j] + tol;
            if (h < 0 && a * a + b * b + h * h < rr * rr) ++below;
        });
        return below >= 3;
    }

    // Calls f(j) for each grain j of the list `which` (rest or all) of the
    // 3 x 3 columns around column c: every grain within a column's width of
    // a point in c.
    template <class F>
    void for_each_around(const Column& c, std::vector<uint32_t> Column::*which, F&& f) const {
        for (int dz = -1; dz <= 1; ++dz)
            for (int dx = -1; dx <= 1; ++dx) {
                const int m = find(c.ix + dx, c.iz + dz);
                if (m >= 0)
                    for (uint32_t j : cols_[size_t(m)].*which) f(j);
            }
    }

    // The height grain g comes to rest at, dropped at `at` (across up) from
    // y_old: touching the highest grain under it (in the 3 x 3 columns
    // around `to`, which hold every grain within reach), or the host.
    float landing(const glm::vec3& at, uint32_t g, const Column& to, float y_old) const {
        const float rg = r_[g];
        float y = kNone;
        for_each_around(to, &Column::all, [&](uint32_t j) {
            if (j == g) return;
            // Offset across up from its components (not |d|² - (d·up)²,
            // which cancels catastrophically far from the origin).
            const glm::vec3 d = x_[j] - at;
            const float a = glm::dot(d, e1_), b = glm::dot(d, e2_), q2 = a * a + b * b, rr = rg + r_[j];
            if (q2 < rr * rr) y = std::max(y, glm::dot(x_[j], up_) + std::sqrt(rr * rr - q2));
        });
        if (host_) y = std::max(y, march_down(at + up_ * y_old, rg));
        return y;
    }

    // A grain touching the host is held by it (not moved).
    bool on_host(uint32_t g) const { return host_ && host_->distance(x_[g]) < r_[g] * 1.1f; }

private:
    static uint64_t key(int ix, int iz) { return (uint64_t(uint32_t(ix)) << 32) | uint64_t(uint32_t(iz)); }
    int add(int ix, int iz) {
        auto [it, fresh] = index_.emplace(key(ix, iz), int(cols_.size()));
        if (fresh) {
            cols_.emplace_back();
            cols_.back().ix = ix, cols_.back().iz = iz;
        }
        return it->second;
    }
    int column_at(const glm::vec3& p) {
        return add(int(std::floor(glm::dot(p, e1_) / s_.cell)), int(std::floor(glm::dot(p, e2_) / s_.cell)));
    }
    void add_neighbours(int c) {
        const int ix = cols_[size_t(c)].ix, iz = cols_[size_t(c)].iz;
        for (int k = 0; k < 8; ++k) add(ix + kDx[k], iz + kDz[k]);
    }
public:
    glm::vec3 centre(const Column& c) const {
        return e1_ * ((float(c.ix) + 0.5f) * s_.cell) + e2_ * ((float(c.iz) + 0.5f) * s_.cell);
    }
private:
    // Marches from p down (against up) to where the host is within `lift`
    // of it, by distance-field steps (a distance never exceeds the vertical
    // distance to the surface below). Returns that height along up, or kNone
    // (no host within kMarch steps or 64 columns' widths, or p inside it).
    float march_down(glm::vec3 p, float lift) const {
        if (!host_) return kNone;
        const float tol = 0.02f * s_.cell, start = glm::dot(p, up_);
        for (int q = 0; q < kMarch; ++q) {
            const float d = host_->distance(p) - lift;
            if (d < 0 && q == 0) return kNone;
            if (d < tol) return glm::dot(p, up_) - std::max(d, 0.0f);
            p -= up_ * d;
            if (start - glm::dot(p, up_) > 64 * s_.cell) return kNone;
        }
        return kNone;
    }

    std::vector<glm::vec3>& x_;
    const std::vector<float>& r_;
    const HostSdf* host_;
    glm::vec3 up_, e1_, e2_;
    AvalancheSettings s_;
    float r_max_ = 0;
    std::vector<Column> cols_;
    std::unordered_map<uint64_t, int> index_;

public:
    std::vector<AvalancheMove> moves_;  // every move made (AvalancheResult::moves)
};

}  // namespace

AvalancheResult avalanche_surface(std::vector<glm::vec3>& x, const std::vector<float>& r,
                                  const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                                  const AvalancheSettings& s) {
    AvalancheResult out;
    if (x.empty() || !(s.tan_angle > 0) || !(s.cell > 0)) {
        out.converged = true;
        return out;
    }
    HeightMap map(x, r, v, host, up, s);
    std::vector<uint8_t> dirty(map.size(), 1), touched;
    for (out.passes = 0; out.passes < s.max_passes;) {
        ++out.passes;
        // The over-steep columns, from the heights at the pass's start.
        std::vector<int> steep;
        for (int c = 0; c < int(map.size()); ++c) {
            if (c < int(dirty.size()) && !dirty[size_t(c)]) continue;
            if (map.col(c).rest.empty()) continue;
            float slope;
            const uint32_t top = map.col(c).rest.back();
            if (!map.over_steep(c, slope, map.layer(top)) || map.on_host(top)) continue;
            steep.push_back(c);
        }
        if (steep.empty()) {
            out.converged = true;
            break;
        }
        // Applied in column order, on one thread: each moves the top grain
        // its column has then to the first destination it lands in at least
        // half a radius lower (a column may give and receive in one pass).
        std::vector<int> changed, blocked;
        for (const int c : steep) {
            if (map.col(c).rest.empty()) continue;
            const uint32_t g = map.col(c).rest.back();
            if (map.on_host(g)) continue;
            bool moved = false;
            for (const int n : map.destinations(c))
                if (map.move_top(c, n, out.passes)) {
                    out.moved_ids.push_back(g);
                    changed.push_back(c), changed.push_back(n);
                    moved = true;
                    break;
                }
            if (!moved) blocked.push_back(c);
        }
        out.moved += changed.size() / 2;
        // The next pass looks at the changed columns and their neighbours.
        dirty.assign(map.size(), 0);
        touched.resize(map.size(), 0);
        for (int c : changed) {
            dirty[size_t(c)] = touched[size_t(c)] = 1;
            for (int k = 0; k < 8; ++k) {
                const int n = map.neighbour(c, k);
                if (n >= 0) dirty[size_t(n)] = touched[size_t(n)] = 1;
            }
        }
        // A blocked column is looked at again (a neighbour's move may free it).
        for (int c : blocked) dirty[size_t(c)] = 1;
        // Every over-steep column blocked (no destination lower by half a
        // radius): nothing more moves, not converged.
        if (changed.empty()) break;
    }
    out.moves = std::move(map.moves_);
    for (size_t c = 0; c < touched.size(); ++c)
        if (touched[c])
            for (uint32_t g : map.col(int(c)).all) out.disturbed.push_back(g);
    std::sort(out.moved_ids.begin(), out.moved_ids.end());
    out.moved_ids.erase(std::unique(out.moved_ids.begin(), out.moved_ids.end()), out.moved_ids.end());
    std::sort(out.disturbed.begin(), out.disturbed.end());
    out.disturbed.erase(std::unique(out.disturbed.begin(), out.disturbed.end()), out.disturbed.end());
    return out;
}

float steepest_surface_slope(const std::vector<glm::vec3>& x, const std::vector<float>& r,
                             const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                             const AvalancheSettings& s) {
    std::vector<glm::vec3> copy = x;
    AvalancheSettings any = s;
    any.tan_angle = 0;
    HeightMap map(copy, r, v, host, up, any);
    float worst = 0;
    for (int c = 0; c < int(map.size()); ++c) {
        if (map.col(c).rest.empty()) continue;
        float slope;
        map.over_steep(c, slope, 0.0f);
        worst = std::max(worst, slope);
    }
    return worst;
}

std::vector<glm::vec3> surface_columns(const std::vector<glm::vec3>& x, const std::vector<float>& r,
                                       const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                                       const AvalancheSettings& s) {
    std::vector<glm::vec3> copy = x;
    HeightMap map(copy, r, v, host, up, s);
    std::vector<glm::vec3> out;
    for (int c = 0; c < int(map.size()); ++c) {
        if (map.col(c).rest.empty()) continue;
        const float h = map.height(c);
        if (h != kNone) out.push_back(map.centre(map.col(c)) + up * h);
    }
    return out;
}

}  // namespace snowfx::plugin::grains
