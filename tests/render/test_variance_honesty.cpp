// The variance every film carries estimates the true error of its pixel
// means (randomised QMC replicas, sampler.h / render_frame.cpp), not an upper
// bound. Over S seeds, per seed s
//   D_s = Σ_p [ reported_p,s - ((x_p,s - m_p)² - v_ref,p) ]
// where m_p is a high-spp reference mean with variance v_ref,p: E[D_s] = 0
// exactly when the reported variances are unbiased, and the D_s are
// independent across seeds, so their mean is tested with Student's t. (The
// samples' plain variance / n, the estimate before replicas, overstated the
// error of these stratified samples and fails this test.)
#include "render_fixture.h"

#include <glm/gtc/matrix_transform.hpp>

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <cstdio>

using namespace snowfx;
using namespace snowfx::test;

namespace {

// A sphere on the ground under sun and sky: soft shadows, a silhouette
// against the sky and lit diffuse interreflection (where QMC stratification
// of the pixel and the light samples pays, so the old estimate overstated).
TestScene sphere_in_sun(int replicas) {
    TestScene t(24, 24);
    t.scene.camera.position = {0, 1.2, 3};
    t.scene.camera.look_at = {0, 0.4, 0};
    t.scene.camera.fov = 0.6;
    t.scene.render.max_depth = 4;
    t.scene.render.replicas = replicas;
    t.material("m", "diffuse").set("color", constant_texture(glm::dvec3(0.7)));
    t.mesh(quad(20), "m");
    t.mesh(uv_sphere(0.5f, 32), "m", glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)), 2);
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 40.0);
    sun.set("angular_diameter", 8.0);  // a wide sun: penumbrae several pixels across
    t.light("sky").set("radiance", glm::dvec3(0.3));
    return t;
}

struct Honesty {
    double t_stat, ratio;
    double t_stat_scaled[2];  // the same with the reported variances x 1.5 and x 1/1.5
};

Honesty measure(int replicas, int spp, int seeds) {
    const TestScene t = sphere_in_sun(replicas);
    const render::Film ref = t.render(64 * spp, 1000);
    const auto& m = layer(ref, "beauty");
    const auto& vref = layer(ref, "variance");
    std::vector<double> D, Dhi, Dlo;
    double reported = 0, actual = 0;
    for (int s = 1; s <= seeds; ++s) {
        const render::Film f = t.render(spp, uint64_t(s));
        const auto& x = layer(f, "beauty");
        const auto& v = layer(f, "variance");
        double d = 0, dhi = 0, dlo = 0;
        for (size_t i = 0; i < x.size(); ++i) {
            const double u = (x[i] - m[i]) * double(x[i] - m[i]) - vref[i];
            d += v[i] - u;
            dhi += 1.5 * v[i] - u;
            dlo += v[i] / 1.5 - u;
            reported += v[i];
            actual += u;
        }
        D.push_back(d);
        Dhi.push_back(dhi);
        Dlo.push_back(dlo);
    }
    auto t_of = [seeds](const std::vector<double>& x) {
        double mean = 0, ss = 0;
        for (double d : x) mean += d / seeds;
        for (double d : x) ss += (d - mean) * (d - mean);
        return mean / std::sqrt(ss / (seeds - 1) / seeds);
    };
    return {t_of(D), reported / actual, {t_of(Dhi), t_of(Dlo)}};
}

}  // namespace

TEST(VarianceHonesty, ReportedVarianceIsTheTrueErrorOfThePixelMean) {
    const int seeds = 20;
    // |t| beyond the two-sided 0.1 % quantile of t with seeds - 1 degrees of freedom.
    const double crit = boost::math::quantile(boost::math::complement(boost::math::students_t(seeds - 1), 0.0005));
    for (int replicas : {2, 4, 8}) {
        const Honesty h = measure(replicas, 16, seeds);
        std::printf("replicas %d, 16 spp: reported / actual variance %.3f, t = %.2f (|t| < %.2f); "
                    "t of 1.5x / 1/1.5x the reported: %.2f / %.2f\n",
                    replicas, h.ratio, h.t_stat, crit, h.t_stat_scaled[0], h.t_stat_scaled[1]);
        EXPECT_LT(std::abs(h.t_stat), crit) << "replicas " << replicas << ": ratio " << h.ratio;
        // The test has the power to see a variance 1.5x too large or too small
        // (the plain sample variance overstated these pixels' error more).
        EXPECT_GT(h.t_stat_scaled[0], crit);
        EXPECT_LT(h.t_stat_scaled[1], -crit);
    }
}

TEST(VarianceHonesty, OneReplicaStoresTheSamplesVarianceAnUpperBound) {
    // With one replica the film stores the samples' variance / n, as snowfx
    // did before replicas: for these stratified samples it overstates the
    // error, and the honesty test above sees it (that test fails this estimate).
    const int seeds = 20;
    const double crit = boost::math::quantile(boost::math::complement(boost::math::students_t(seeds - 1), 0.0005));
    const Honesty h = measure(1, 16, seeds);
    std::printf("one replica, 16 spp: reported / actual variance %.3f, t = %.2f\n", h.ratio, h.t_stat);
    EXPECT_GT(h.ratio, 1.2);
    EXPECT_GT(h.t_stat, crit);
}
