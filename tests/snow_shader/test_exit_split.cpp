// Splitting at a walk's exit (material_snow.cpp `exit_rays`): at the exits
// of walks entered past the camera ray's hit, n lattice rays of the exit
// lobe's density find the lights that only BSDF sampling finds (the constant
// sky beside a sun), and the exit lobe's own ray no longer counts them. The
// two estimators must have the same mean.
//
// Set-up (built facing +y, then placed by axis_placements): a diffuse floor
// (albedo 0.5) with a thick snow block standing on it 5 cm beside the spot
// the camera looks at straight down, so that half of what the floor sees
// below the sky is the block's side: the floor's light comes in large part
// from the sky through walks entered at depth 1, whose exits are split.
// Lit by a constant sky of radiance 1 and a sun (the sky's selection pmf is
// then 0: the case splitting handles).
#include "render/render_fixture.h"
#include "scene_helpers.h"
#include "axis_placements.h"

#include "media/walk_counters.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <string>
#include <utility>

using namespace snowfx;
using namespace snowfx::test;

namespace {

struct Result {
    ImageStat stat;
    uint64_t split_exits = 0;  // exits whose sky was split
};

Result render_floor(int exit_rays, uint64_t seed, const glm::mat4& place) {
    TestScene t(8, 8);
    place_camera(t, place, {0, 1.5f, 0}, {0, 0, 0}, {0, 0, -1}, 0.5);
    t.material("floor", "diffuse").set("color", constant_texture(glm::dvec3(0.5)));
    ParamSet& m = t.material("snow", "snow");
    set(m, "mode", std::string("coefficients"));
    set(m, "sigma_t", glm::dvec3(1000.0));  // mean free path 1 mm
    set(m, "albedo", glm::dvec3(0.999));
    set(m, "g", 0.85);
    set(m, "specular", 0.0);
    set(m, "exit_rays", int64_t(exit_rays));
    t.light("sky");  // radiance 1
    ParamSet& sun = t.light("sun");
    sun.set("elevation", 50.0);
    sun.set("irradiance", 1.0);
    t.mesh(box({4, 1, 4}), "floor", place * glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0)), 1);
    t.mesh(box({0.5, 0.3, 0.5}), "snow", place * glm::translate(glm::mat4(1), glm::vec3(0.3f, 0.15f, 0)), 2);
    media::global_walk_counters().reset();
    const render::Film f = t.render(256, seed);
    Result r;
    r.stat = image_stat(f, 1);
    r.split_exits = media::global_walk_counters().split_exits();
    return r;
}

}  // namespace

// Tolerance: the two renders are independent (other seeds), so their
// difference has variance se_a² + se_b², each se from the film's per-pixel
// variance of the mean (image_stat); 3 of its standard deviations.
TEST(ExitSplit, SplitExitsKeepTheMeanInEveryCoordinatePlaneAndFarAway) {
    uint64_t seed = 41;
    for (const auto& [where, place] : axis_placements(glm::vec3(7000, -4000, 6000), "oblique, 1e4 m away")) {
        const Result plain = render_floor(0, ++seed, place);
        for (const int n : {1, 4}) {
            const Result split = render_floor(n, ++seed, place);
            const double tol = 3 * std::sqrt(plain.stat.se * plain.stat.se + split.stat.se * split.stat.se);
            EXPECT_NEAR(split.stat.mean, plain.stat.mean, tol)
                << "facing " << where << ", " << n << " exit rays: split " << split.stat.mean << " +- "
                << split.stat.se << ", one exit ray " << plain.stat.mean << " +- " << plain.stat.se;
            EXPECT_EQ(plain.split_exits, 0u) << "facing " << where;
            EXPECT_GT(split.split_exits, 1000u) << "facing " << where << ": few exits were split";
            // A useful check, not a bound: the snow's light is a good part of the floor's.
            EXPECT_LT(plain.stat.se, 0.01 * plain.stat.mean) << "facing " << where;
        }
    }
}
