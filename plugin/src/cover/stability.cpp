// Angle-of-repose stability, step 1: retention. On a face of tilt theta the
// deposit keeps a fraction that is 1 below (repose - 5 deg), the dusting
// fraction above the repose angle, linear between: that part is cohesive and
// stays where it fell (docs/cover.md check 3). The tilt is that of a patch
// about the depth across (retention_radius, cluster_graph.h): the face as a
// cohesive layer of that depth sees it, so a scan's small scales facing up
// on a steep flank do not each hold a fleck of the full deposit (the grey
// salt and pepper of issue 25). The rest is loose snow; settle_on
// (settle.cpp) moves it downhill over the same patches and lets it come to
// rest at the angle of repose.
#include "cover/cluster_graph.h"
#include "cover/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover {

Settled apply_stability(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                        double spacing, double scene_scale, const Context* ctx) {
    if (!s.stability) {
        for (auto& c : surfaces) c.thickness = c.deposit;
        return {};
    }
    const double stable_deg = s.repose_deg - kReposeTaperDeg;
    auto retained = [&](double tilt) {
        if (tilt <= stable_deg) return 1.0;
        if (tilt >= s.repose_deg) return s.dusting;
        double x = (tilt - stable_deg) / kReposeTaperDeg;
        return 1.0 + x * (s.dusting - 1.0);
    };
    std::vector<std::vector<double>> loose_kg(surfaces.size());
    for (size_t si = 0; si < surfaces.size(); ++si) loose_kg[si].assign(surfaces[si].positions.size(), 0.0);
    // One graph for both steps: the patch that decides what stays also moves
    // what does not (settling over the finer 6 mm nodes cost the dragon 1.8 s
    // more for the same retained layer; docs/cover-speed.md).
    const ClusterGraph g = build_clusters(surfaces, retention_radius(s, spacing));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, g.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t n = r.begin(); n != r.end(); ++n) {
            const uint32_t si = g.surface[n], o = g.offset[si];
            CoveredSurface& c = surfaces[si];
            const double keep = retained(glm::degrees(std::acos(std::clamp(double(g.support[n].y), -1.0, 1.0))));
            for (uint32_t k = g.member_start[n]; k < g.member_start[n + 1]; ++k) {
                const uint32_t v = g.member[k] - o;
                c.thickness[v] = c.deposit[v] * keep;
                loose_kg[si][v] = std::max(0.0, c.deposit[v] - c.thickness[v]) * c.area[v] * s.density;
            }
        }
    });
    if (ctx) ctx->check_cancel();
    return settle_on(g, surfaces, scene, s, spacing, scene_scale, loose_kg, ctx);
}

}  // namespace snowfx::plugin::cover
