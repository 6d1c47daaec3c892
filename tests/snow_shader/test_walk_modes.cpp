// The snow material's walk modes, set from the scene ("walk": "fast" |
// "exact"), rendered: a thick index-matched slab of a strongly forward-
// scattering medium (g = 0.89, omega = 0.99) under a uniform sky, seen
// straight down. The exact mode (Henyey–Greenstein throughout) gives the
// half-space value computed by adding–doubling (tests/media/
// half_space_reference.h) within 3 standard errors; the default takes far
// fewer scattering events per walk (its similarity switch), and its bias is
// measured in tests/media/test_walk_modes.cpp.
#include "render/render_fixture.h"

#include "media/half_space_reference.h"
#include "media/walk_counters.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;

namespace {

struct Result {
    ImageStat pixel;
    double events_per_walk = 0, lost = 0;
};

Result render_slab(const char* walk) {
    TestScene t(8, 8);
    t.scene.camera.position = {0, 1.5, 0};
    t.scene.camera.look_at = {0, 0.5, 0};
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.02;
    ParamSet& m = t.material("slab", "snow");
    for (auto& [name, value] : std::vector<std::pair<std::string, ParamSet::Value>>{
             {"mode", std::string("coefficients")}, {"sigma_t", glm::dvec3(1000.0)}, {"albedo", glm::dvec3(0.99)},
             {"g", 0.89}, {"specular", 0.0}, {"walk", std::string(walk)}}) {
        m.set(name, value);
        m.explicit_names.push_back(name);
    }
    t.light("sky");
    ParamSet box = default_params(*primitive_params("box"));
    box.set("size", glm::dvec3(4.0, 1.0, 4.0));  // optical depth 1000
    t.mesh(std::make_shared<TriangleMesh>(make_primitive("box", box)), "slab");
    media::global_walk_counters().reset();
    Result r;
    r.pixel = image_stat(t.render(256, 9), 0);
    const media::WalkStats ws = media::global_walk_counters().snapshot();
    r.events_per_walk = ws.mean_bounces();
    r.lost = ws.walks ? ws.capped_weight.x / double(ws.walks) : 0;
    return r;
}

}  // namespace

TEST(WalkModes, ExactModeRendersTheAnisotropicHalfSpace) {
    const double exact = media::testing::half_space_reflectance(0.99, 0.89).normal;
    const Result ex = render_slab("exact"), fast = render_slab("fast");
    ASSERT_LT(ex.pixel.se, 0.01);
    EXPECT_GE(exact, ex.pixel.mean - 3 * ex.pixel.se) << "exact mode " << ex.pixel.mean << " se " << ex.pixel.se;
    EXPECT_LE(exact, ex.pixel.mean + ex.lost + 3 * ex.pixel.se) << "exact mode " << ex.pixel.mean << " se " << ex.pixel.se;
    // The scene's choice reached the walk: HG throughout scatters ~1/(1-g) times as often
    // (measured: 162 events per walk against 26 for the half-space in tests/media).
    EXPECT_GT(ex.events_per_walk, 3 * fast.events_per_walk)
        << "exact " << ex.events_per_walk << " events per walk, fast " << fast.events_per_walk;
    RecordProperty("exact_pixel", std::to_string(ex.pixel.mean));
    RecordProperty("fast_pixel", std::to_string(fast.pixel.mean));
    RecordProperty("reference", std::to_string(exact));
}
