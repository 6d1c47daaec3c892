// Repose cones where falls land on a sheltered patch (fall_landing.h).
#include "cover/fall_landing.h"

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover {

void pile_at_landings(CoveredSurface& c, const std::vector<uint32_t>& members, const std::vector<Landing>& landings,
                      double kg, double tan_repose, double density) {
    double landed = 0;
    for (const Landing& l : landings) landed += l.kg;
    if (!(kg > 0) || !(landed > 0) || members.empty()) return;
    std::vector<std::pair<double, uint32_t>> by_distance(members.size());  // (horizontal distance, member)
    for (const Landing& l : landings) {
        const double m = kg * (l.kg / landed);
        if (!(m > 0)) continue;
        const glm::dvec3 f(c.positions[l.vertex]);
        for (size_t j = 0; j < members.size(); ++j) {
            const glm::dvec3 q(c.positions[members[j]]);
            by_distance[j] = {std::hypot(q.x - f.x, q.z - f.z), members[j]};
        }
        std::sort(by_distance.begin(), by_distance.end());
        // The cone's apex height H: m = density * sum over d_j < H / tan of
        // area_j * (H - tan * d_j), piecewise linear in H; grow the ring of
        // vertices it covers until H stays inside it.
        double a = 0, ad = 0, H = 0;
        size_t k = 0;
        for (; k < by_distance.size(); ++k) {
            const uint32_t v = by_distance[k].second;
            a += c.area[v], ad += c.area[v] * by_distance[k].first;
            if (!(a > 0)) continue;
            H = (m / density + tan_repose * ad) / a;
            if (k + 1 == by_distance.size() || H <= tan_repose * by_distance[k + 1].first) break;
        }
        // Thickness H - tan * d on the covered ring; the sum is exactly m / density over area.
        double put = 0;
        for (size_t j = 0; j <= k && j < by_distance.size(); ++j) {
            const uint32_t v = by_distance[j].second;
            const double t = std::max(0.0, H - tan_repose * by_distance[j].first);
            c.thickness[v] += t;
            put += t * c.area[v] * density;
        }
        // Rounding (and a ring vertex exactly at the toe): the rest on the landing vertex's ring.
        const double rest = m - put;
        if (rest != 0) {
            for (size_t j = 0; j <= k && j < by_distance.size(); ++j) c.thickness[by_distance[j].second] += rest / (density * a);
        }
    }
}

}  // namespace snowfx::plugin::cover
