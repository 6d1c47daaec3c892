// Angle-of-repose stability, step 1: retention. On a face of tilt theta the
// deposit keeps a fraction that is 1 below (repose - 5 deg), the dusting
// fraction above the repose angle, linear between: that part is cohesive and
// stays where it fell (docs/cover.md check 3). The rest is loose snow; it
// is handed to settle_loose_snow (settle.cpp), which moves it downhill and
// lets it come to rest at the angle of repose.
#include "cover/coverage.h"

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover {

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
    std::vector<std::vector<double>> loose_kg(surfaces.size());
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        loose_kg[si].assign(c.positions.size(), 0.0);
        for (size_t v = 0; v < c.positions.size(); ++v) {
            const double tilt = glm::degrees(std::acos(std::clamp(double(c.support[v].y), -1.0, 1.0)));
            c.thickness[v] = c.deposit[v] * retained(tilt);
            loose_kg[si][v] = std::max(0.0, c.deposit[v] - c.thickness[v]) * c.area[v] * s.density;
        }
    }
    return settle_loose_snow(surfaces, scene, s, spacing, scene_scale, loose_kg, ctx);
}

}  // namespace snowfx::plugin::cover
