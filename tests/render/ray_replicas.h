// Randomised QMC along one ray: R independent scramblings (sampler seeds
// 1000 + r) of an n-sample estimate, for tests of how well a sampling
// routine is stratified. Their spread is the true error of an n-sample
// mean; the sample variance / n is what independent samples would give.
#pragma once

#include "render/frame_scene.h"
#include "render/integrator/integrator.h"

#include <algorithm>
#include <cmath>

namespace snowfx::test {

struct RayReplicas {
    double mean, se;       // grand mean over the replicas, its standard error
    double rqmc_variance;  // variance of one n-sample mean, from the replicas' spread
    double mc_variance;    // what n independent samples would give: sample variance / n
};

// `value` maps a path's radiance (glm::vec3) to the scalar measured.
template <class Value>
RayReplicas ray_replicas(const render::FrameScene& fs, const render::Ray& ray, int n, int replicas, int max_depth,
                         Value value) {
    double sum_m = 0, sum_m2 = 0, sum_v = 0;
    for (int r = 0; r < replicas; ++r) {
        double s1 = 0, s2 = 0;
        for (int i = 0; i < n; ++i) {
            render::Sampler s(0, 0, uint32_t(i), 1000 + uint64_t(r));
            const double v = value(render::trace_path(fs, ray, s, max_depth).L);
            s1 += v;
            s2 += v * v;
        }
        const double m = s1 / n;
        sum_m += m;
        sum_m2 += m * m;
        sum_v += (s2 / n - m * m) * n / (n - 1);
    }
    const double mean = sum_m / replicas;
    const double var_of_mean = (sum_m2 / replicas - mean * mean) * replicas / (replicas - 1);
    return {mean, std::sqrt(std::max(0.0, var_of_mean) / replicas), var_of_mean, sum_v / replicas / n};
}

}  // namespace snowfx::test
