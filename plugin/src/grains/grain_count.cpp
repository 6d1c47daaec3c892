// The radius for a grain count (grain_count.h): seed, count what the hold
// rule keeps, rescale, until the count is the target's.
#include "grains/grain_count.h"

#include "grains/grain_seeding.h"
#include "grains/grain_start.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace snowfx::plugin::grains {

float radius_for_seeds(double volume_m3, double target) {
    return float(std::cbrt(volume_m3 / target) / double(kSeedSpacing));
}

GrainCount radius_for_grains(const HostSdf& region, const HostSdf* host, const glm::vec3& lo, const glm::vec3& hi,
                             double volume_m3, double target, uint64_t seed, const HoldAngles* angles, float packing,
                             const glm::vec3& up, double tolerance, int max_passes) {
    GrainCount out;
    float radius = radius_for_seeds(volume_m3, target);
    for (int pass = 1; pass <= max_passes; ++pass) {
        std::vector<glm::vec4> seeds = seed_grains(region, lo, hi, radius, seed);
        size_t made = seeds.size();
        if (angles && host && !seeds.empty()) {
            const std::vector<SeedColumn> columns = compact_seeds(region, host, seeds, packing, up);
            made -= hold_seeds(columns, seeds, packing, *angles, up).dropped;
        }
        out = {radius, seeds.size(), made, pass};
        if (made == 0 || std::abs(double(made) / target - 1) <= tolerance) break;
        // at most halve or double a pass (a count far off: a first guess far off)
        radius *= float(std::clamp(std::cbrt(double(made) / target), 0.5, 2.0));
    }
    return out;
}

}  // namespace snowfx::plugin::grains
