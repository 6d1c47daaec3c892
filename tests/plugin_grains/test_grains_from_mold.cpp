// source = "mold": the grains generator builds the cover and the mold on a
// covered object and fills the mold's level set with grains.
#include "grain_scenes.h"
#include "snowfx/common/constants.h"

#include "generator_run.h"
#include "grains/grain_seeding.h"
#include "grains/repose.h"
#include "grains/seed_hold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace snowfx::plugin;
using namespace grains_test;

namespace {

const glm::vec3 kCentre(0, 0.15f, 0);
constexpr float kRadius = 0.15f;

// A ball of radius 15 cm resting on y = 0, the only (TARGET) mesh.
Run run(std::vector<snowfx_param_value> params) {
    std::vector<glm::vec3> pos;
    std::vector<uint32_t> idx;
    grains_test::icosphere(kRadius, 4, pos, idx);
    std::vector<float> flat;
    for (auto& p : pos) flat.insert(flat.end(), {p.x + kCentre.x, p.y + kCentre.y, p.z + kCentre.z});
    snowfx_mesh_in m{};
    m.struct_size = sizeof m;
    m.name = "ball";
    m.flags = SNOWFX_MESH_TARGET;
    const float id[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    std::memcpy(m.transform, id, sizeof id);
    m.vertex_count = uint32_t(pos.size());
    m.positions = flat.data();
    m.triangle_count = uint32_t(idx.size() / 3);
    m.indices = idx.data();
    params.push_back(text("source", "mold"));
    params.push_back(text("output", "points"));  // the grains themselves
    return run_grains({m}, params, 3);
}

}  // namespace

// The grain count follows from radius and volume: one uniform candidate per
// cell of side s = 2.2 r, kept when at least r inside the mold, i.e. inside
// the mold shrunk by r, whose volume is V − S r to first order (Steiner), S
// the mold's area. So N ≈ (V − S r) / s³, i.e. a packing fraction of
// π/6 (2/2.2)³ ≈ 0.39 of V − S r. Only the ~S / s² cells the shrunk
// surface cuts are random (plus Steiner's curvature term and the level
// set's voxelisation): the count is allowed 3 √(S / s²) from the prediction.
// The seeding's count is the grains plus the seeds the preset could not
// hold where the cover put them (seeds_unheld, grains/seed_hold.h).
TEST(GrainsFromMold, CountFollowsRadiusAndMoldVolume) {
    const float r = 0.005f;
    auto run_ = run({num("grain_radius", r), num("frames", 0, SNOWFX_PARAM_INT), num("depth", 0.06),
                     num("rays", 16, SNOWFX_PARAM_INT), num("voxel_size", 0.005)});
    ASSERT_EQ(run_.error, "");
    const double V = stat(run_.out, "snow_volume_m3"), S = stat(run_.out, "snow_area_m2");
    const double N = stat(run_.out, "grain_count") + stat(run_.out, "seeds_unheld");
    const double s = snowfx::plugin::grains::kSeedSpacing * r;
    const double expected = (V - S * r) / (s * s * s);
    const double tolerance = 3 * std::sqrt(S / (s * s));
    const double fraction = N * 4.0 / 3.0 * snowfx::common::kPi * r * r * r / (V - S * r);
    std::printf("mold V %.5f m3, S %.4f m2: %.0f grains, expected %.0f +- %.0f; packing fraction %.3f (cells %.3f)\n",
                V, S, N, expected, tolerance, fraction, snowfx::common::kPi / 6 * std::pow(2 / 2.2, 3));
    EXPECT_GT(N, 5 * tolerance);  // enough grains that the prediction is resolved to 20 %
    EXPECT_NEAR(N, expected, tolerance);
    // Seeded grains lie on the ball's upper side, wholly outside it.
    ASSERT_EQ(run_.out.points.size(), 1u);
    for (auto& g : run_.out.points[0].xyzr) {
        ASSERT_GE(glm::length(glm::vec3(g) - kCentre), kRadius + r - 0.5f * 0.0025f) << "grain inside the ball";
        ASSERT_GT(g.y, kCentre.y - 0.5f * kRadius) << "grain under the ball";
    }
}

// Settling for a few frames: no grain ends inside the ball (its level set
// has voxel r / 2: half a voxel of tolerance) and grains move down, not up.
TEST(GrainsFromMold, GrainsSettleOnTheCoveredObject) {
    const float r = 0.006f;
    auto a = run({num("grain_radius", r), num("frames", 0, SNOWFX_PARAM_INT), num("depth", 0.05),
                  num("rays", 16, SNOWFX_PARAM_INT)});
    auto b = run({num("grain_radius", r), num("frames", 3, SNOWFX_PARAM_INT), num("depth", 0.05),
                  num("rays", 16, SNOWFX_PARAM_INT)});
    ASSERT_EQ(a.error, "");
    ASSERT_EQ(b.error, "");
    const auto &before = a.out.points[0].xyzr, &after = b.out.points[0].xyzr;
    EXPECT_EQ(stat(b.out, "grains_lost"), 0.0);
    ASSERT_EQ(before.size(), after.size());
    double mean_dy = 0;
    for (size_t i = 0; i < after.size(); ++i) {
        EXPECT_GE(glm::length(glm::vec3(after[i]) - kCentre), kRadius + r - 0.5f * 0.5f * r - 0.05f * r)
            << "grain " << i << " inside the ball";
        mean_dy += double(after[i].y - before[i].y);
    }
    mean_dy /= double(after.size());
    EXPECT_LT(mean_dy, 0.0) << "grains should settle down";
}

// With a repose preset the cover's angle-of-repose step takes the angle the
// grains hold on a face + the cover's 5° taper (granular: atan μk 31° + 5°,
// grains/seed_hold.h cover_repose_deg) instead of its own snow_type's
// (fluffy 50° by default): on the ball a face's tilt is its polar angle from
// the top, so the mold, and the grains seeded in it, end near 36° instead of
// 50°. With the cover at 50° the seeds past 42° are there but not made (the
// preset cannot hold them): counted in seeds_unheld.
TEST(GrainsFromMold, ReposePresetIsTheCoversAngle) {
    const float r = 0.005f;
    double unheld = 0;  // the last run's seeds_unheld
    auto seeded = [&](std::vector<snowfx_param_value> extra) {
        std::vector<snowfx_param_value> p = {num("grain_radius", r), num("frames", 0, SNOWFX_PARAM_INT),
                                             num("depth", 0.05), num("rays", 16, SNOWFX_PARAM_INT),
                                             text("repose", "granular")};
        p.insert(p.end(), extra.begin(), extra.end());
        grains_test::Run run_ = run(p);
        EXPECT_EQ(run_.error, "");
        unheld = stat(run_.out, "seeds_unheld");
        std::vector<double> polar;  // degrees from the top, per grain
        if (run_.out.points.size() == 1)
            for (auto& g : run_.out.points[0].xyzr)
                polar.push_back(glm::degrees(std::acos(glm::normalize(glm::vec3(g) - kCentre).y)));
        return polar;
    };
    const std::vector<double> preset = seeded({});
    const double preset_unheld = unheld;
    const std::vector<double> steep = seeded({num("repose_angle", 50)});
    const double steep_unheld = unheld;
    auto beyond = [](const std::vector<double>& v, double deg) {
        return double(std::count_if(v.begin(), v.end(), [&](double a) { return a > deg; }));
    };
    ASSERT_GT(preset.size(), 400u);
    ASSERT_GT(steep.size(), 400u);
    // A grain centre sits about a radius above the face it rests on: allow
    // one grain's angular size as seen from the ball's centre.
    const double size_deg = glm::degrees(double(r) / (kRadius + 0.025));
    const grains::ReposePreset& granular = grains::repose_preset("granular");
    const double cover_deg =
        grains::cover_repose_deg(grains::hold_angles(glm::radians(granular.angle_deg), granular.kinetic_friction));
    const double edge = 42 + size_deg;
    std::printf("grains beyond %.1f deg: preset %.0f of %zu (%.0f seeds unheld), cover at 50 deg %.0f of %zu (beyond "
                "50 deg: %.0f; %.0f seeds unheld)\n",
                edge, beyond(preset, edge), preset.size(), preset_unheld, beyond(steep, edge), steep.size(),
                beyond(steep, 50), steep_unheld);
    EXPECT_NEAR(cover_deg, 36.0, 0.1);
    EXPECT_LE(beyond(preset, cover_deg + size_deg), 0.01 * double(preset.size()))
        << "the cover kept snow steeper than its angle, " << cover_deg << "°";
    EXPECT_LE(beyond(steep, edge), 0.01 * double(steep.size())) << "grains seeded where the preset cannot hold them";
    // The cover did put snow past 42°: the seeds there are counted, not made.
    EXPECT_GE(beyond(steep, edge) + steep_unheld, 0.05 * double(steep.size() + steep_unheld))
        << "with the cover at 50° the snow should reach past 42°";
    EXPECT_GT(steep_unheld, preset_unheld);
}

TEST(GrainsFromMold, BadInputIsRejected) {
    EXPECT_NE(run({num("grain_radius", 0.005), num("depth", -1)}).error.find("depth"), std::string::npos);
    EXPECT_NE(run({num("grain_radius", 0.005), num("voxel_size", 0)}).error.find("voxel_size"), std::string::npos);
    EXPECT_NE(run({num("grain_radius", 1e-5), num("rays", 8, SNOWFX_PARAM_INT)}).error.find("grain_radius"),
              std::string::npos);
}
