// Thin snow over an opaque host, rendered as the cover generator builds it:
// the snow mesh's lower boundary lies on the host's surface (or cuts a
// little into it). Light that crosses the layer must reach the host and come
// back with the host's albedo — the adding method of radiative transfer:
//     R = R_s + T_s a T_d / (1 - a R_d)
// with the layer's own reflectance R_s / transmittance T_s for the view
// direction and R_d / T_d for diffuse light, estimated here by walks in an
// analytic slab with no host at all. The host shows through only as much
// as T_s lets it; thick snow hides it.
#include "render/render_fixture.h"
#include "scene_helpers.h"
#include "axis_placements.h"
#include "snowfx/common/constants.h"

#include "media/analytic_boundary.h"
#include "media/random_walk.h"
#include "media/walk_counters.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace snowfx;
using namespace snowfx::test;

namespace {

constexpr double kSigmaT = 1000.0, kOmega = 0.999, kG = 0.85;  // mean free path 1 mm

media::MediumCoefficients medium() {
    media::MediumCoefficients m;
    m.sigma_t = glm::dvec3(kSigmaT);
    m.albedo = glm::dvec3(kOmega);
    m.g = kG;
    return m;
}

struct Split { double top = 0, bottom = 0, se_top = 0, se_bottom = 0; };

// Walks into an analytic slab (no host): energy out of the top and bottom.
Split slab_split(double thickness, bool diffuse, int n, uint64_t seed) {
    const media::SlabBoundary slab(thickness);
    const media::WalkSettings settings;
    double st = 0, sb = 0, qt = 0, qb = 0;
    for (int i = 0; i < n; ++i) {
        media::Rng rng(media::mix_seed(seed, uint64_t(i)));
        glm::dvec3 dir(0, -1, 0);
        if (diffuse) {
            const double r = std::sqrt(rng.uniform()), phi = 2 * snowfx::common::kPi * rng.uniform();
            dir = glm::dvec3(r * std::cos(phi), -std::sqrt(1 - r * r), r * std::sin(phi));
        }
        const media::WalkResult w = media::random_walk(medium(), settings, glm::dvec3(0.0), dir, slab, rng);
        if (!w.exited) continue;
        const double v = w.weight.x;
        if (w.normal.y > 0) st += v, qt += v * v;
        else sb += v, qb += v * v;
    }
    Split s;
    s.top = st / n;
    s.bottom = sb / n;
    s.se_top = std::sqrt(std::max(qt / n - s.top * s.top, 0.0) / n);
    s.se_bottom = std::sqrt(std::max(qb / n - s.bottom * s.bottom, 0.0) / n);
    return s;
}

struct Reference { double value = 0, se = 0; };

// The adding method over a Lambertian host of albedo a, seen straight down
// under a uniform sky of radiance 1 (= the directional albedo, by reciprocity).
Reference adding(double thickness, double a) {
    // Light from above: n for the view direction, d diffuse. The slab is
    // symmetric, so diffuse light coming back up from the host crosses it
    // with T_d = d.bottom and is sent back down with R_d = d.top.
    const Split n = slab_split(thickness, false, 100000, 17), d = slab_split(thickness, true, 100000, 29);
    const double Rs = n.top, Ts = n.bottom, Td = d.bottom, Rd = d.top;
    const double denom = 1 - a * Rd;
    Reference r;
    r.value = Rs + Ts * a * Td / denom;
    // Delta method over the independent estimates (Td and Rd share walks: their
    // errors are added, not combined in quadrature, to stay conservative).
    const double dTs = a * Td / denom, dTd = Ts * a / denom, dRd = Ts * a * Td * a / (denom * denom);
    r.se = std::sqrt(n.se_top * n.se_top + dTs * dTs * n.se_bottom * n.se_bottom) + dTd * d.se_bottom + dRd * d.se_top;
    return r;
}

// A 4 x 4 m host box (top at y = 0 before `place`) of albedo a, a snow
// layer on it from y = bottom to y = bottom + thickness, the camera looking
// straight at it along -y; `place` (rigid) moves the whole set-up.
ImageStat render_layer(double thickness, double bottom, double a, uint64_t seed, const glm::mat4& place = glm::mat4(1)) {
    TestScene t(8, 8);
    place_camera(t, place, {0, 1.5f, 0}, {0, 0, 0}, {0, 0, -1}, 0.02);
    t.material("host", "diffuse").set("color", constant_texture(glm::dvec3(a)));
    ParamSet& m = t.material("snow", "snow");
    set(m, "mode", std::string("coefficients"));
    set(m, "sigma_t", glm::dvec3(kSigmaT));
    set(m, "albedo", glm::dvec3(kOmega));
    set(m, "g", kG);
    set(m, "specular", 0.0);
    t.light("sky");  // radiance 1 from every direction: the orientation does not matter
    t.mesh(box({4, 1, 4}), "host", place * glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0)), 1);
    t.mesh(box({4, thickness, 4}), "snow",
           place * glm::translate(glm::mat4(1), glm::vec3(0, float(bottom + thickness / 2), 0)), 2);
    return image_stat(t.render(256, seed), 1);
}

// The set-up facing each axis direction, and turned obliquely 1 km from the origin.
std::vector<std::pair<std::string, glm::mat4>> placements() { return axis_placements(glm::vec3(700, -500, 600), "oblique, 1 km away"); }

}  // namespace

// Layers of optical depth 0.5, 3 and 20 lying on the host (shared boundary),
// and one whose lower boundary cuts 0.3 mm into the host (so 0.3 mm of it
// is host): each renders what the adding method gives, facing every axis
// direction and far from the origin. Before walks met the host they left
// through the shared boundary into it and were lost: thin snow rendered
// darker than the bare host.
TEST(ThinSnow, LayerOnAnOpaqueHostMatchesTheAddingMethod) {
    const double a = 0.3;
    struct Case { double thickness, bottom; };
    const auto places = placements();
    uint64_t seed = 5;
    for (const Case c : {Case{0.5e-3, 0.0}, Case{3e-3, 0.0}, Case{20e-3, 0.0}, Case{3.3e-3, -0.3e-3}}) {
        const double above_host = c.thickness + std::min(c.bottom, 0.0);
        const Reference ref = adding(above_host, a);
        for (const auto& [where, place] : places) {
            const ImageStat s = render_layer(c.thickness, c.bottom, a, ++seed, place);
            EXPECT_NEAR(s.mean, ref.value, 4 * std::sqrt(s.se * s.se + ref.se * ref.se))
                << "layer " << c.thickness * 1e3 << " mm from y = " << c.bottom * 1e3 << " mm facing " << where
                << ": render " << s.mean << " +- " << s.se << ", adding method " << ref.value << " +- " << ref.se;
        }
    }
}

// Deep snow hides the host: over black and over white the same value.
TEST(ThinSnow, DeepSnowHidesTheHost) {
    const ImageStat black = render_layer(0.5, 0.0, 0.0, 7), white = render_layer(0.5, 0.0, 1.0, 7);
    EXPECT_NEAR(black.mean, white.mean, 4 * std::sqrt(black.se * black.se + white.se * white.se));
    EXPECT_GT(black.mean, 0.5);
}
