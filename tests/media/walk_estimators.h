// Monte Carlo estimators over random walks for the media tests: directional
// and diffuse albedo of a medium under a uniform sky of radiance 1 with an
// index-matched boundary (every walk that exits sees radiance 1).
#pragma once

#include "media/henyey_greenstein.h"
#include "media/random_walk.h"
#include "snowfx/common/constants.h"

#include <cmath>

namespace snowfx::media::testing {

struct Estimate {
    glm::dvec3 mean{0.0}, se{0.0};  // per channel
    WalkStats stats;
    glm::dvec3 max_sample{0.0};
    glm::dvec3 lost() const {       // measured cap loss per walk
        return stats.walks ? stats.capped_weight / double(stats.walks) : glm::dvec3(0.0);
    }
};

enum class Incidence { Normal, Diffuse };

// Walks entering at the origin of a surface with outward normal +y.
inline Estimate estimate_albedo(const MediumCoefficients& medium, const WalkSettings& settings,
                                const WalkBoundary& boundary, Incidence incidence, int n,
                                uint64_t seed, glm::dvec3 entry = glm::dvec3(0.0)) {
    glm::dvec3 sum(0.0), sum_sq(0.0);
    Estimate e;
    for (int i = 0; i < n; ++i) {
        Rng rng(mix_seed(seed, uint64_t(i)));
        glm::dvec3 dir(0, -1, 0);
        if (incidence == Incidence::Diffuse) {  // cosine-weighted into the medium
            double r = std::sqrt(rng.uniform()), phi = 2.0 * snowfx::common::kPi * rng.uniform();
            dir = glm::dvec3(r * std::cos(phi), -std::sqrt(std::max(0.0, 1.0 - r * r)), r * std::sin(phi));
        }
        WalkResult w = random_walk(medium, settings, entry, dir, boundary, rng);
        e.stats.add(w);
        sum += w.weight;
        sum_sq += w.weight * w.weight;
        e.max_sample = glm::max(e.max_sample, w.weight);
    }
    e.mean = sum / double(n);
    e.se = glm::sqrt(glm::max(sum_sq / double(n) - e.mean * e.mean, 0.0) / double(n));
    return e;
}

inline MediumCoefficients isotropic(double omega, double sigma_t = 1.0) {
    MediumCoefficients m;
    m.sigma_t = glm::dvec3(sigma_t);
    m.albedo = glm::dvec3(omega);
    m.g = 0.0;
    return m;
}

}  // namespace snowfx::media::testing
