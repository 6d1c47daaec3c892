// The settler (settler.h, the model at the top of settle.cpp): piling.
// Each resting vertex with loose snow is brought to the stable state: its
// edges and triangles no steeper than the angle of repose, its top under its
// clearance.
#include "cover/settler.h"

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover::settling {

size_t Settler::pile() {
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

void Settler::settle(uint32_t v) {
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
        if (taken > 0) move(v, low, taken, SnowRoute::excess);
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

void Settler::relax_edge(uint32_t v, uint32_t w, double d) {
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
    move(v, w, m, SnowRoute::spread);
    touched(v);
}

void Settler::relax_triangle(uint32_t t) {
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
            if (dm[j] > 0) move(v[i], v[j], -dm[i] * (dm[j] / gain), SnowRoute::spread);
    }
    for (int i = 0; i < 3; ++i) touched(v[i]);
}

}  // namespace snowfx::plugin::cover::settling
