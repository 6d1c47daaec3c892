// Wind drift (optional): snow is scoured from windward faces and exposed
// ground and deposited on leeward faces and in the shelter of obstacles.
// Each sample's deposit is weighted by
//   g = max(0, 1 + bias * (n_h . w) + bias * (2 * shelter - 1) - bias * scour),
// n_h the horizontal part of the normal, w the wind direction, shelter the
// fraction of near-horizontal rays cast upwind that hit an obstacle within the
// fetch (the lee drift), scour the fraction cast downwind that hit one within
// half the fetch (the wind accelerating around an obstacle's windward foot);
// then every deposit is rescaled so the total mass is unchanged.
#include "core/rng.h"
#include "cover/coverage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::cover {

void apply_wind(std::vector<CoveredSurface>& surfaces, const core::RayScene& scene, const CoverSettings& s,
                double scene_scale) {
    if (!(s.wind_bias > 0)) return;
    const glm::dvec3 w = s.wind_direction;  // horizontal unit
    const double fetch = s.wind_fetch > 0 ? s.wind_fetch : 10.0 * s.depth;
    const float offset = float(1e-5 * scene_scale);
    const int kRays = 9;
    double before = 0, after = 0;
    std::vector<std::vector<double>> weight(surfaces.size());
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        weight[si].assign(c.positions.size(), 0.0);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, c.positions.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t v = r.begin(); v != r.end(); ++v) {
                if (c.deposit[v] <= 0) continue;
                const glm::dvec3 n = c.normals[v];
                int upwind = 0, downwind = 0;
                const glm::vec3 origin = c.positions[v] + glm::vec3(n) * offset;
                for (int k = 0; k < kRays; ++k) {
                    // Fanned over +-30 degrees, 5 degrees above the horizon.
                    double a = glm::radians(-30.0 + 60.0 * k / (kRays - 1));
                    glm::dvec3 up(0, 1, 0), side = glm::cross(up, w);
                    glm::dvec3 d = std::cos(a) * w + std::sin(a) * side;
                    glm::dvec3 lift = up * std::tan(glm::radians(5.0));
                    upwind += scene.occluded(origin, glm::vec3(glm::normalize(lift - d)), 0.0f, float(fetch));
                    downwind += scene.occluded(origin, glm::vec3(glm::normalize(lift + d)), 0.0f, float(0.5 * fetch));
                }
                const double shelter = double(upwind) / kRays, scour = double(downwind) / kRays;
                glm::dvec3 nh(n.x, 0, n.z);
                weight[si][v] = std::max(0.0, 1.0 + s.wind_bias * (glm::dot(nh, w) + 2 * shelter - 1 - scour));
            }
        });
        for (size_t v = 0; v < c.positions.size(); ++v) {
            before += c.deposit[v] * c.area[v];
            after += weight[si][v] * c.deposit[v] * c.area[v];
        }
    }
    if (!(after > 0)) return;
    const double scale = before / after;
    for (size_t si = 0; si < surfaces.size(); ++si)
        for (size_t v = 0; v < surfaces[si].positions.size(); ++v) surfaces[si].deposit[v] *= weight[si][v] * scale;
}

}  // namespace snowfx::plugin::cover
